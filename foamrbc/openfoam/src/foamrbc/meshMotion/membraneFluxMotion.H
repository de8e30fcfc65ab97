/*---------------------------------------------------------------------------*\
Class
    Foam::membraneFluxMotion

Description
    Moves the membrane points so that the membrane's outer surface sweeps
    over a step the volume its face fluxes carry, while every membrane cell
    keeps its volume: the red cell's volume, and so its cytosol's, change by
    the net flux into them, which the pressure equation makes zero to its
    tolerance.

    Why: the points move with velocities interpolated from cell centres,
    which are not the divergence-free face fluxes. The volume the membrane
    sweeps then differs from phi dt and the enclosed volume drifts: a red
    cell grew ~2e-5 per step on the straight 8.5 um capillary and 2 to 3.6 %
    over the capillary transits, all of it taken back by the dilation of
    conserveVolume. Most of the drift came from the hourglass damping and
    the membrane cell volume projection, which move the surface points with
    no regard to the flow.

    Only the outer surface follows its fluxes. Inside the membrane the face
    fluxes carry a circulation that the cell velocities do not (the elastic
    force and the pressure jump balance at faces, not at cell centres):
    through the rim of a parachute it reached 30 % of the flux of the cell's
    translation, and points made to follow every membrane face sheared the
    membrane cells (non-orthogonality 41 -> 55 deg in 55 ms). The inner
    surface's fluxes are not constraints of their own: with the cells'
    volumes and the outer surface's, they would be linearly dependent.

    How: after the points have moved (and the hourglass damping), project
    the membrane points onto the constraints
        S_f(x) = s_f phi_f dt / sin(theta)   (outer faces f),
        M_c(x) = M_c0                        (membrane cells c),
    S_f the int r dA of the quadrilateral the face's meridian edge sweeps
    from its start-of-step position x0 (the swept volume over sin(theta) on
    the wedge), s_f the sign of its normal against the face's, M_c a cell's
    int r dA. The projection is the smallest move that meets them:
    Gauss-Newton steps delta = J^T y, (J J^T) y = -residual, solved by
    conjugate gradients. Points on the back wedge plane follow their front
    twins, axis points keep r = 0.
\*---------------------------------------------------------------------------*/

#ifndef foamrbc_membraneFluxMotion_H
#define foamrbc_membraneFluxMotion_H

#include "membraneCellVolumes.H"
#include "surfaceFields.H"

namespace Foam
{

class membraneFluxMotion
{
    const membraneCellVolumes& cells_;

    //- Front points (start, end) of each outer face's meridian edge
    List<Pair<label>> edges_;

    //- The mesh face of each edge
    labelList faces_;

    //- +1 where the edge's left normal (in (x, r)) is along the face's normal
    scalarField signs_;

    //- Volume of a wedge cell over its int r dA: sin(theta)
    scalar wedgeFactor_;

    //- Typical int r dA of a membrane cell: the scale of the tolerance
    scalar momentScale_;

public:

    membraneFluxMotion(const membraneCellVolumes& cells, const membraneSolid& solid);

    //- Project the membrane points x (start of the step: x0) onto the
    //  surface flux constraints of the step dt and, with keepCells, the
    //  membrane cell volumes. Returns the largest flux mismatch before the
    //  projection, over a membrane cell's volume; cellVolumeError is the
    //  largest relative membrane cell volume error before it.
    scalar apply
    (
        pointField& x,
        const pointField& x0,
        const surfaceScalarField& phi,
        scalar dt,
        bool keepCells,
        const membraneMeshMotion& motion,
        scalar& cellVolumeError
    ) const;
};

} // End namespace Foam

#endif
