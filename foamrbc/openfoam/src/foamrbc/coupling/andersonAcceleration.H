/*---------------------------------------------------------------------------*\
Class
    Foam::andersonAcceleration

Description
    Anderson acceleration of a fixed-point iteration x <- g(x) (Walker & Ni,
    SIAM J. Numer. Anal. 49, 2011, "type II", mixing 1).

    rbcFoam's outer iteration (stress at the iterate, then SIMPLEC at fixed
    stress) converges linearly, slowly where the step is hard: the slow
    modes are few, so a combination of the last few iterates removes them.
    With r_k the residual to be fitted (here the velocity change g(x_k) - x_k)
    and g_k the map's output, the next iterate is
        x_{k+1} = g_k - sum_j gamma_j (g_{j+1} - g_j),
        gamma = argmin | r_k - sum_j gamma_j (r_{j+1} - r_j) |_2 ,
    an affine combination (weights summing to one) of outputs: every linear
    constraint the outputs satisfy (conservative face fluxes on the fixed mesh
    of the step, boundary values) holds for it too. The fitted residual and
    the combined state need not be the same vector.

    The history restarts when the map is not smooth (reset()) and when a
    residual exceeds restartGrowth times the smallest in the history, which
    keeps a bad extrapolation from steering the iteration.
\*---------------------------------------------------------------------------*/

#ifndef foamrbc_andersonAcceleration_H
#define foamrbc_andersonAcceleration_H

#include "scalarField.H"
#include "DynamicList.H"

namespace Foam
{

class andersonAcceleration
{
    //- Number of differences kept (0: plain fixed-point iteration)
    const label depth_;

    //- Restart when |r_k| exceeds this times the smallest |r| kept
    const scalar restartGrowth_;

    //- The last depth_ + 1 fitted residuals and outputs, oldest first
    DynamicList<scalarField> residuals_;
    DynamicList<scalarField> outputs_;
    DynamicList<scalar> residualNorms_;

    label restarts_;

public:

    andersonAcceleration(const label depth, const scalar restartGrowth = 10);

    bool active() const { return depth_ > 0; }

    //- Forget the history (a new step, or a step where the map jumped)
    void reset();

    //- Replace the output g_k by the accelerated next iterate
    void extrapolate(const scalarField& residual, scalarField& output);

    //- Restarts since construction (for the log)
    label restarts() const { return restarts_; }
};

} // End namespace Foam

#endif
