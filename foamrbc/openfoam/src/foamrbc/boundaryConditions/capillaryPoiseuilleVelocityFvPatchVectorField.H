/*---------------------------------------------------------------------------*\
Class
    Foam::capillaryPoiseuilleVelocityFvPatchVectorField

Description
    Poiseuille flow for a fixed flow rate Q through an end of a wedge
    capillary, in the end's current radius: the camera's outlet, whose
    radius changes as the window travels along R(x).

    The radius R is the largest point radius of the patch (its corner on the
    wall) and each face gets the mean over its annulus r1..r2 of
    u = 2 Q/(pi R^2) (1 - r^2/R^2), i.e. 2 Q/(pi R^2) (1 - (r1^2 + r2^2)/(2 R^2)),
    along the axis and out of the domain, so that the flux over the faces is
    that of Poiseuille flow Q on any radial partition of the section. It is
    re-evaluated from the patch's current geometry every time the boundary
    conditions are updated; on a fixed patch it equals the fixed profile
    foamrbc writes for the standard ALE.

    Usage:
        outlet { type capillaryPoiseuilleVelocity; flowRate 2.84e-14; value uniform (0 0 0); }
\*---------------------------------------------------------------------------*/

#ifndef foamrbc_capillaryPoiseuilleVelocityFvPatchVectorField_H
#define foamrbc_capillaryPoiseuilleVelocityFvPatchVectorField_H

#include "fixedValueFvPatchFields.H"

namespace Foam
{

class capillaryPoiseuilleVelocityFvPatchVectorField
:
    public fixedValueFvPatchVectorField
{
    //- Flow rate through the full revolution [m^3/s]
    scalar flowRate_;

public:

    TypeName("capillaryPoiseuilleVelocity");

    capillaryPoiseuilleVelocityFvPatchVectorField
    (
        const fvPatch&,
        const DimensionedField<vector, volMesh>&
    );

    capillaryPoiseuilleVelocityFvPatchVectorField
    (
        const fvPatch&,
        const DimensionedField<vector, volMesh>&,
        const dictionary&
    );

    capillaryPoiseuilleVelocityFvPatchVectorField
    (
        const capillaryPoiseuilleVelocityFvPatchVectorField&,
        const fvPatch&,
        const DimensionedField<vector, volMesh>&,
        const fvPatchFieldMapper&
    );

    capillaryPoiseuilleVelocityFvPatchVectorField
    (
        const capillaryPoiseuilleVelocityFvPatchVectorField&
    );

    capillaryPoiseuilleVelocityFvPatchVectorField
    (
        const capillaryPoiseuilleVelocityFvPatchVectorField&,
        const DimensionedField<vector, volMesh>&
    );

    virtual tmp<fvPatchVectorField> clone() const
    {
        return tmp<fvPatchVectorField>
        (
            new capillaryPoiseuilleVelocityFvPatchVectorField(*this)
        );
    }

    virtual tmp<fvPatchVectorField> clone
    (
        const DimensionedField<vector, volMesh>& iF
    ) const
    {
        return tmp<fvPatchVectorField>
        (
            new capillaryPoiseuilleVelocityFvPatchVectorField(*this, iF)
        );
    }

    scalar flowRate() const { return flowRate_; }

    //- The face velocities for the patch's current geometry
    tmp<vectorField> poiseuilleValues() const;

    virtual void updateCoeffs();

    virtual void write(Ostream&) const;
};

} // End namespace Foam

#endif
