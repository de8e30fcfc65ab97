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

    Any law can carry an area-dilation term (optional entry areaModulus K,
    [Pa], default 0 = the seed's solid): the 200 nm solid conserves its
    volume, so it gains area by thinning, resisted only by its shear
    modulus. A real red cell membrane resists area change ~4e4 times more
    than shear (K_a = 0.288 N/m, Evans, Waugh & Melnik 1976, Biophys. J.
    16:585) and lyses beyond 2-4 % of area; the term is Skalak's area term
    (Skalak et al. 1973, Biophys. J. 13:245) for the 3D layer. With the
    reference normal N of the membrane and the isochoric Fbar, the area
    stretch of the layer is Js = |Fbar^-T N| (Nanson's formula at J = 1) and

        W_area = K/2 (Js - 1)^2,   tau_area = -K (Js - 1) Js dev(n n),

    n the current normal: an isotropic in-plane tension K (Js - 1) Js, i.e.
    K_a (Js - 1) per unit length with the surface modulus K_a = K h0.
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

    //- Area-dilation modulus K = K_a/h0 [Pa]; 0 without the area term
    const scalar areaModulus_;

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

    //- Modulus of the implicit elastic viscosity of the time stepping [Pa]:
    //  the secant shear modulus 2 W1(I1bar), plus, with the area term, the
    //  isotropic viscosity that resists the layer's in-plane equibiaxial
    //  stretching as the term does, K (2 Js - 1)/3 (d/dt of K (Js - 1) Js
    //  against the 2 eta D of that motion). Without it the outer iterations
    //  see the area term's stiffness undamped and need ~7x more steps
    //  (inflated shell, K = 10 G0)
    scalar secantModulus(const tensor& F, const vector& N) const;

    //- Area-dilation modulus K [Pa] (0: the seed's solid)
    scalar areaModulus() const
    {
        return areaModulus_;
    }

    //- Extra (deviatoric) Cauchy stress 2 W1(I1bar) dev(Bbar) for the
    //  deformation gradient F, plus the area term for the reference
    //  membrane normal N (unit vector; unused without the area term)
    symmTensor stress(const tensor& F, const vector& N) const;

    //- Area stretch Js = |Fbar^-T N| of the layer with reference normal N
    static scalar areaStretch(const tensor& F, const vector& N);

    //- Isochoric first invariant of F
    static scalar isochoricI1(const tensor& F);
};

} // End namespace Foam

#endif
