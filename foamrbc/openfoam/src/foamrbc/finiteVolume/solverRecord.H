/*---------------------------------------------------------------------------*\
    foamrbc

Description
    forgetSolverPerformance: empty the mesh's record of the time step's
    linear solves.

    Every fvMatrix::solve appends its performance to that record, re-reading
    the whole list from a dictionary entry and writing it back; the record
    is emptied only when the time index changes. A step of rbcFoam makes
    hundreds of solves (outer iterations x SIMPLEC passes, species
    sub-steps), so the record's cost grows with their square: half of the
    run time at ~60 outer iterations per step (docs/validation/
    solver-cost.md). foamrbc reads each solve's residual from its return
    value, and nothing in a foamrbc case reads the record.
\*---------------------------------------------------------------------------*/

#ifndef foamrbc_solverRecord_H
#define foamrbc_solverRecord_H

#include "fvMesh.H"

namespace Foam
{

inline void forgetSolverPerformance(const fvMesh& mesh)
{
    const_cast<dictionary&>(mesh.solverPerformanceDict()).clear();
}

} // End namespace Foam

#endif
