/*---------------------------------------------------------------------------*\
Class
    Foam::membraneConstraint

Description
    A correction of the membrane points after they have moved with the
    interpolated velocity and before the fluid mesh follows them. rbcFoam
    applies its constraints in the order of a list (rbcSolver):
      1. membraneHourglass: damps the membrane cells' hourglass modes;
      2. membraneFluxMotion (RBC membraneFollowsFlux yes): the outer
         surface's flux modes and the membrane cell volumes together, or else
         membraneVolumeConstraint (conserveMembraneCells yes): the membrane
         cell volumes alone.
    Each records what it corrected in the step's record.

Class
    Foam::membraneVolumeConstraint

Description
    The membrane cell volumes (membraneCellVolumes::apply) as a constraint.
\*---------------------------------------------------------------------------*/

#ifndef foamrbc_membraneConstraint_H
#define foamrbc_membraneConstraint_H

#include "membraneCellVolumes.H"
#include "redCellMeasures.H"
#include "surfaceFields.H"

namespace Foam
{

//- The step a constraint corrects the membrane points of
struct membraneStep
{
    //- Mesh points at the start of the step
    const pointField& startPoints;
    //- The converged face fluxes of the step
    const surfaceScalarField& phi;
    scalar deltaT;
    const fluidMeshMotion& motion;
};


class membraneConstraint
{
public:

    virtual ~membraneConstraint() = default;

    //- Correct the membrane point positions x of the step, and record the
    //  size of the correction in info
    virtual void apply
    (
        pointField& x,
        const membraneStep& step,
        stepInfo& info
    ) const = 0;
};


class membraneVolumeConstraint
:
    public membraneConstraint
{
    const membraneCellVolumes& cells_;

public:

    explicit membraneVolumeConstraint(const membraneCellVolumes& cells)
    :
        cells_(cells)
    {}

    virtual void apply(pointField& x, const membraneStep& step, stepInfo& info) const
    {
        info.membraneVolumeError = cells_.apply(x, step.motion);
    }
};

} // End namespace Foam

#endif
