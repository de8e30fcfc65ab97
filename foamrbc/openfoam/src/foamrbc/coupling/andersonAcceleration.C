#include "andersonAcceleration.H"
#include "scalarMatrices.H"

Foam::andersonAcceleration::andersonAcceleration
(
    const label depth,
    const scalar restartGrowth
)
:
    depth_(max(depth, label(0))),
    restartGrowth_(restartGrowth),
    restarts_(0)
{}


void Foam::andersonAcceleration::reset()
{
    residuals_.clear();
    outputs_.clear();
    residualNorms_.clear();
}


void Foam::andersonAcceleration::extrapolate
(
    const scalarField& residual,
    scalarField& output
)
{
    if (!depth_) return;

    const scalar norm = Foam::sqrt(gSumSqr(residual));
    if (residualNorms_.size() && norm > restartGrowth_*min(residualNorms_))
    {
        reset();
        ++restarts_;
    }

    residuals_.append(residual);
    outputs_.append(output);
    residualNorms_.append(norm);
    if (residuals_.size() > depth_ + 1)
    {
        residuals_.remove(0);
        outputs_.remove(0);
        residualNorms_.remove(0);
    }

    const label m = residuals_.size() - 1;
    if (m == 0) return;

    // Normal equations of the least-squares fit on the residual differences;
    // m <= depth is small, and the Tikhonov term only guards against
    // (nearly) parallel differences
    List<scalarField> dR(m);
    for (label j = 0; j < m; ++j)
    {
        dR[j] = residuals_[j + 1] - residuals_[j];
    }
    scalarSquareMatrix A(m, Zero);
    List<scalar> b(m, Zero);
    scalar trace = 0;
    for (label i = 0; i < m; ++i)
    {
        for (label j = 0; j <= i; ++j)
        {
            A(i, j) = A(j, i) = gSumProd(dR[i], dR[j]);
        }
        b[i] = gSumProd(dR[i], residual);
        trace += A(i, i);
    }
    if (trace <= VSMALL) return;
    for (label i = 0; i < m; ++i)
    {
        A(i, i) += 1e-12*trace;
    }
    LUsolve(A, b);

    for (label j = 0; j < m; ++j)
    {
        output -= b[j]*(outputs_[j + 1] - outputs_[j]);
    }
}
