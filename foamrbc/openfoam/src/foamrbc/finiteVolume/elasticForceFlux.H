/*---------------------------------------------------------------------------*\
Class
    Foam::elasticForceFlux

Description
    The elastic force div(tau) of the membrane as a face "flux" f.Sf that the
    pressure gradient can balance exactly at rest (balanced forces).

    A membrane's normal stress tau_nn jumps from about -T/h to 0 across its
    surfaces. Spread as a cell force, that jump reaches the pressure equation
    through face interpolation and, being ~R/h larger than the net curvature
    load 2T/R, any asymmetry in that interpolation shows up as a wrong
    pressure jump and a spurious flow. So the stress is split,
        tau = q I + tau',   q = n.tau.n  (n: membrane normal, q = 0 outside),
    and div(tau) = grad q + div(tau'): the jump part enters as snGrad(q)|Sf|,
    the same discrete gradient as the pressure's, so p takes it up exactly;
    tau' has no normal-normal jump and its (bounded) divergence is carried to
    the faces by the path integral between the two cell centres (each cell's
    force weighted by the part of the segment inside it), not by linear
    interpolation, which would give a thin membrane cell's force the length of
    its larger neighbour.

    The membrane normal is the gradient of the layer depth (0 in the cytosol,
    1..L through the membrane layers, L + 1 in the plasma), on the current
    mesh.
\*---------------------------------------------------------------------------*/

#ifndef foamrbc_elasticForceFlux_H
#define foamrbc_elasticForceFlux_H

#include "fvMesh.H"
#include "volFields.H"
#include "surfaceFields.H"
#include "membraneSolid.H"

namespace Foam
{

class elasticForceFlux
{
    const fvMesh& mesh_;

    const membraneSolid& solid_;

    //- Layer depth of each cell (topological, fixed)
    scalarField depth_;

public:

    elasticForceFlux(const fvMesh& mesh, const membraneSolid& solid);

    //- Unit outward membrane normal in membrane cells, zero elsewhere
    tmp<volVectorField> membraneNormals() const;

    //- Face force flux [N/m^3 m^2] of the elastic stress tau
    tmp<surfaceScalarField> flux(const volSymmTensorField& tau) const;
};

} // End namespace Foam

#endif
