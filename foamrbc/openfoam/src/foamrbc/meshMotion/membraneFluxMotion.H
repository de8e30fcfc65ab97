/*---------------------------------------------------------------------------*\
Class
    Foam::membraneFluxMotion

Description
    Moves the membrane points so that the smooth modes of the volume the
    membrane's outer surface sweeps over a step are those of its face
    fluxes, while every membrane cell keeps its volume. Mode 0 is the red
    cell's volume: it changes by the net flux into the cell, which the
    pressure equation makes zero to its tolerance, and so does the
    cytosol's.

    Why: the points move with velocities interpolated from cell centres,
    which are not the divergence-free face fluxes. The volume the membrane
    sweeps then differs from phi dt and the enclosed volume drifts, all of
    it taken back by the dilation of conserveVolume. Most of it came from
    the hourglass damping and the
    membrane cell volume projection, which move the surface points with no
    regard to the flow.

    Why modes, not faces: made to sweep its own flux, every outer face
    pins its points' normal motion to the flow, and the hourglass damping
    can no longer act there: the hourglass mismatch grew and the shape
    with it. Following every face of the membrane cells was worse: inside
    the membrane the face fluxes carry a circulation the cell velocities do
    not, and the points that followed it sheared the membrane cells. The inner
    surface is no constraint of its own: with the cells' volumes and the
    outer surface its fluxes are linearly dependent.

    Why one mode by default (RBC membraneFluxModes 1, the red cell's
    volume): with more, a straight capillary ran well, but where the cell
    expands after a constriction the surface's spurious face fluxes bent
    it; one mode follows the interpolated motion's shape there.
    Measurements of all three: docs/decisions/solver-history.md.

    How: after the points have moved (and the hourglass damping), project
    the membrane points onto the constraints
        sum_f w_k(s_f) (S_f(x) - sigma_f phi_f dt / sin(theta)) = 0,
            w_k = cos(k pi s), k < nModes, per red cell's outer surface,
        M_c(x) = M_c0  (membrane cells c),
    s_f the arc length to face f's middle along the surface over its
    length, S_f the int r dA of the quadrilateral the face's meridian edge
    sweeps from its start-of-step position x0 (the swept volume over
    sin(theta) on the wedge), sigma_f the sign of its edge's normal against
    the face's, M_c a cell's int r dA. The projection is the smallest move that
    meets them: Gauss-Newton steps delta = J^T y, (J J^T) y = -residual,
    solved by conjugate gradients. Points on the back wedge plane follow
    their front twins, axis points keep r = 0.
\*---------------------------------------------------------------------------*/

#ifndef foamrbc_membraneFluxMotion_H
#define foamrbc_membraneFluxMotion_H

#include "membraneConstraint.H"

namespace Foam
{

class membraneFluxMotion
:
    public membraneConstraint
{
    const membraneCellVolumes& cells_;

    //- Whether the membrane cells keep their volumes too
    //  (RBC conserveMembraneCells)
    bool keepCells_;

    //- Front points (start, end) of each outer face's meridian edge
    List<Pair<label>> edges_;

    //- The mesh face of each edge
    labelList faces_;

    //- +1 where the edge's left normal (in (x, r)) is along the face's normal
    scalarField signs_;

    //- Edges (a red cell's outer surface) and weights of each mode
    //  constrained: cos(k pi s), s the arc length along the surface
    List<labelList> modeEdges_;
    List<scalarField> modeWeights_;

    //- Volume of a wedge cell over its int r dA: sin(theta)
    scalar wedgeFactor_;

    //- Typical int r dA of a membrane cell: the scale of the tolerance
    scalar momentScale_;

public:

    membraneFluxMotion
    (
        const membraneCellVolumes& cells,
        const membraneSolid& solid,
        const pointField& initialPoints,
        label nModes,
        bool keepCells
    );

    //- Project the membrane points x (start of the step: x0) onto the
    //  outer surface's flux modes of the step dt and, with keepCells, the
    //  membrane cell volumes. Returns the largest face's flux mismatch
    //  before the projection, over a membrane cell's volume; cellVolumeError
    //  is the largest relative membrane cell volume error before it.
    scalar apply
    (
        pointField& x,
        const pointField& x0,
        const surfaceScalarField& phi,
        scalar dt,
        bool keepCells,
        const fluidMeshMotion& motion,
        scalar& cellVolumeError
    ) const;

    //- As a constraint of the step: the flux mismatch in
    //  info.membraneFluxMismatch, the cell volume error in
    //  info.membraneVolumeError
    virtual void apply(pointField& x, const membraneStep& step, stepInfo& info) const
    {
        info.membraneFluxMismatch = apply
        (
            x, step.startPoints, step.phi, step.deltaT, keepCells_, step.motion,
            info.membraneVolumeError
        );
    }
};

} // End namespace Foam

#endif
