/*---------------------------------------------------------------------------*\
Class
    Foam::mechanicalLaws::neoHookean

Description
    Incompressible neo-Hookean solid, W = G0/2 (I1 - 3): Yeoh with C = 0,
    kept as its own class to show a law is one more class.
\*---------------------------------------------------------------------------*/

#ifndef foamrbc_neoHookean_H
#define foamrbc_neoHookean_H

#include "mechanicalLaw.H"

namespace Foam
{
namespace mechanicalLaws
{

class neoHookean
:
    public mechanicalLaw
{
    const scalar G0_;

public:

    TypeName("neoHookean");

    explicit neoHookean(const dictionary& dict);

    scalar W(const scalar I1) const override
    {
        return 0.5*G0_*(I1 - 3);
    }

    scalar W1(const scalar) const override
    {
        return 0.5*G0_;
    }

    scalar shearModulus() const override
    {
        return G0_;
    }
};

} // End namespace mechanicalLaws
} // End namespace Foam

#endif
