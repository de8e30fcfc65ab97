/*---------------------------------------------------------------------------*\
Class
    Foam::mechanicalLaws::yeoh

Description
    Yeoh's law as the seed uses it (after Mills et al. 2004):
        W = G0/2 (I1 - 3) + C (I1 - 3)^3
    with G0 = mu0/h0 (mu0 = 11.3 uN/m, h0 = 200 nm gives 56.5 Pa) and
    C = G0/30.
\*---------------------------------------------------------------------------*/

#ifndef foamrbc_yeoh_H
#define foamrbc_yeoh_H

#include "mechanicalLaw.H"

namespace Foam
{
namespace mechanicalLaws
{

class yeoh
:
    public mechanicalLaw
{
    const scalar G0_;
    const scalar C_;

public:

    TypeName("yeoh");

    explicit yeoh(const dictionary& dict);

    scalar W(const scalar I1) const override
    {
        const scalar e = I1 - 3;
        return 0.5*G0_*e + C_*e*e*e;
    }

    scalar W1(const scalar I1) const override
    {
        const scalar e = I1 - 3;
        return 0.5*G0_ + 3*C_*e*e;
    }

    scalar shearModulus() const override
    {
        return G0_;
    }
};

} // End namespace mechanicalLaws
} // End namespace Foam

#endif
