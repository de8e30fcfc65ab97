/*---------------------------------------------------------------------------*\
    foamrbc — red blood cells in OpenFOAM

Class
    Foam::mechanicalLaw

Description
    Hyperelastic law of the incompressible membrane solid, W = W(I1), selected
    at run time from constant/membraneProperties:

        mechanicalLaw { type yeoh; G0 56.5; C 1.883; }

    For an incompressible solid whose energy depends on I1 only, the Cauchy
    stress is -p I + 2 W1 B. The isotropic part is taken by the pressure, so
    the law returns the extra stress 2 W1(I1bar) dev(Bbar), with the isochoric
    Bbar = J^(-2/3) F F^T: the discrete J is close to, not exactly, 1 and the
    isochoric split keeps a small volume error from showing up as stress.

    A new law is one more class: derive, implement W1() and W(), and
    addToRunTimeSelectionTable.
\*---------------------------------------------------------------------------*/

#ifndef foamrbc_mechanicalLaw_H
#define foamrbc_mechanicalLaw_H

#include "dictionary.H"
#include "tensor.H"
#include "symmTensor.H"
#include "autoPtr.H"
#include "runTimeSelectionTables.H"

namespace Foam
{

class mechanicalLaw
{
protected:

    //- The law's coefficients dictionary (for error messages)
    const dictionary& dict_;

    //- Read a coefficient that must be > 0 (or >= 0), failing with the entry's name
    scalar readModulus(const word& name, bool allowZero) const;

public:

    TypeName("mechanicalLaw");

    declareRunTimeSelectionTable
    (
        autoPtr,
        mechanicalLaw,
        dictionary,
        (const dictionary& dict),
        (dict)
    );

    explicit mechanicalLaw(const dictionary& dict);

    static autoPtr<mechanicalLaw> New(const dictionary& dict);

    virtual ~mechanicalLaw() = default;

    //- Strain energy density W(I1) [Pa]
    virtual scalar W(const scalar I1) const = 0;

    //- dW/dI1 [Pa]
    virtual scalar W1(const scalar I1) const = 0;

    //- Small-strain shear modulus [Pa]
    virtual scalar shearModulus() const = 0;

    //- Secant shear modulus 2 W1 at the given I1 [Pa] (for the implicit
    //  elastic viscosity of the time stepping)
    scalar secantShearModulus(const scalar I1) const
    {
        return 2*W1(I1);
    }

    //- Extra (deviatoric) Cauchy stress 2 W1(I1bar) dev(Bbar) for the
    //  deformation gradient F
    symmTensor stress(const tensor& F) const;

    //- Isochoric first invariant of F
    static scalar isochoricI1(const tensor& F);
};

} // End namespace Foam

#endif
