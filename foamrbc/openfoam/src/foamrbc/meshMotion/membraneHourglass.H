/*---------------------------------------------------------------------------*\
Class
    Foam::membraneHourglass

Description
    Damps the hourglass modes of the membrane cells: point motions that no
    cell's deformation gradient sees.

    Why: F is the least-squares affine fit of a cell's points to their
    reference positions, so a quadrilateral meridian cell has two point
    patterns (8 coordinates, 6 affine parameters) that change neither F nor,
    therefore, the stress: nothing resists them. Undamped, a single outer
    node at a parachute's rim grew into a spike, the rim's cells sheared
    until the run remeshed, and each remesh reset a shape that had drifted
    (measurements: docs/decisions/solver-history.md).

    How: after the points have moved, each membrane point moves a fraction
    omega towards the mean, over the membrane cells it belongs to, of the
    position their affine maps give it,
        x_p <- x_p + omega (< xbar_c + G_c (X_p - Xbar_c) >_c - x_p),
    in meridian coordinates (G_c the 2x2 least-squares map of cell c's
    front wedge polygon from its reference positions X). An affine field is
    left exactly as it is, and on a uniform grid so is a quadratic one (the
    cell maps' errors at a shared node cancel); a spike is not. Applied
    before the membrane cell volume projection, which then restores the
    cells' volumes.
\*---------------------------------------------------------------------------*/

#ifndef foamrbc_membraneHourglass_H
#define foamrbc_membraneHourglass_H

#include "membraneConstraint.H"

namespace Foam
{

class membraneHourglass
:
    public membraneConstraint
{
    const membraneCellVolumes& cells_;

    //- Reference positions of the points (membraneSolid::referencePoints)
    const pointField& X_;

    //- Fraction of the mismatch removed per step (0: off)
    scalar omega_;

public:

    membraneHourglass
    (
        const membraneCellVolumes& cells,
        const pointField& referencePoints,
        scalar omega
    );

    bool active() const { return omega_ > 0; }

    //- Damp the hourglass modes of the points x (reference positions X);
    //  returns the largest mismatch before the damping [m] (measured with
    //  the damping off too)
    scalar apply
    (
        pointField& x,
        const pointField& X,
        const fluidMeshMotion& motion
    ) const;

    //- As a constraint of the step: the points' reference positions, and
    //  the mismatch in info.membraneHourglass
    virtual void apply(pointField& x, const membraneStep& step, stepInfo& info) const
    {
        info.membraneHourglass = apply(x, X_, step.motion);
    }
};

} // End namespace Foam

#endif
