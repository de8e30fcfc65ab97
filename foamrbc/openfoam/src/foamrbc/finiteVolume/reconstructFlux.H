/*---------------------------------------------------------------------------*\
Function
    Foam::reconstructFlux

Description
    Cell vector from face fluxes, u_c = inv(sum Sf Sf/|Sf|) & sum Sf phi_f/|Sf|,
    the same operator as fvc::reconstruct but with the 3x3 system inverted
    cell by cell. v1912's fvc::reconstruct decides which directions to drop
    from the tensor of the *first* cell, which on our wedge meshes (tiny
    cells next to the axis) gave velocities of 1e10 m/s in axis cells.
\*---------------------------------------------------------------------------*/

#ifndef foamrbc_reconstructFlux_H
#define foamrbc_reconstructFlux_H

#include "volFields.H"
#include "surfaceFields.H"

namespace Foam
{

tmp<volVectorField> reconstructFlux(const surfaceScalarField& phi);

}

#endif
