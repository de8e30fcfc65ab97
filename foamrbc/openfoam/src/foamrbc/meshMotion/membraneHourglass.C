#include "membraneHourglass.H"
#include "fluidMeshMotion.H"
#include "vector2DField.H"

Foam::membraneHourglass::membraneHourglass
(
    const membraneCellVolumes& cells,
    const pointField& referencePoints,
    scalar omega
)
:
    cells_(cells),
    X_(referencePoints),
    omega_(omega)
{
    if (omega < 0 || omega > 1)
    {
        FatalErrorInFunction
            << "RBC hourglassDamping = " << omega
            << ": the fraction of the hourglass mismatch removed per step must lie in [0, 1]"
            << exit(FatalError);
    }
}


Foam::scalar Foam::membraneHourglass::apply
(
    pointField& x,
    const pointField& X,
    const fluidMeshMotion& motion
) const
{
    const List<labelList>& polygons = cells_.polygons();
    if (polygons.empty()) return 0;

    vector2DField predicted(x.size(), Zero);
    labelList count(x.size(), 0);
    for (const labelList& poly : polygons)
    {
        vector2D xMean(Zero), XMean(Zero);
        for (const label p : poly)
        {
            xMean += fluidMeshMotion::meridian(x[p]);
            XMean += fluidMeshMotion::meridian(X[p]);
        }
        xMean /= poly.size();
        XMean /= poly.size();

        // G = (sum dx dX^T)(sum dX dX^T)^-1, in 2x2 components
        scalar XX = 0, XR = 0, RR = 0, xX = 0, xR = 0, rX = 0, rR = 0;
        for (const label p : poly)
        {
            const vector2D dX(fluidMeshMotion::meridian(X[p]) - XMean);
            const vector2D dx(fluidMeshMotion::meridian(x[p]) - xMean);
            XX += dX.x()*dX.x(); XR += dX.x()*dX.y(); RR += dX.y()*dX.y();
            xX += dx.x()*dX.x(); xR += dx.x()*dX.y();
            rX += dx.y()*dX.x(); rR += dx.y()*dX.y();
        }
        const scalar det = XX*RR - XR*XR;
        if (det <= VSMALL) continue;
        const scalar iXX = RR/det, iXR = -XR/det, iRR = XX/det;
        const scalar Gxx = xX*iXX + xR*iXR, GxR = xX*iXR + xR*iRR;
        const scalar Grx = rX*iXX + rR*iXR, GrR = rX*iXR + rR*iRR;

        for (const label p : poly)
        {
            const vector2D dX(fluidMeshMotion::meridian(X[p]) - XMean);
            const vector2D guess
            (
                xMean.x() + Gxx*dX.x() + GxR*dX.y(),
                xMean.y() + Grx*dX.x() + GrR*dX.y()
            );
            predicted[p] += guess;
            ++count[p];
        }
    }

    const scalar rTol = 1e-9*mag(max(x) - min(x));
    vector2DField mismatch(x.size(), Zero);
    forAll(count, p)
    {
        if (!count[p]) continue;
        const vector2D m(fluidMeshMotion::meridian(x[p]));
        mismatch[p] = predicted[p]/count[p] - m;
        if (m.y() < rTol) mismatch[p].y() = 0;  // axis points stay on the axis
    }

    // Only the part of the mismatch that varies from point to point: where
    // the membrane bends on a graded or curved grid the cell maps disagree
    // smoothly along it (a real shape), and damping that flattened the rim
    // (docs/decisions/solver-history.md); a spike is its own neighbours'
    // opposite
    const labelListList& pointPoints = cells_.mesh().pointPoints();
    scalar worst = 0;
    pointField moved(x);
    forAll(count, p)
    {
        if (!count[p]) continue;
        vector2D neighbours(Zero);
        label n = 0;
        for (const label q : pointPoints[p])
        {
            if (count[q])
            {
                neighbours += mismatch[q];
                ++n;
            }
        }
        vector2D rough(n ? mismatch[p] - neighbours/n : mismatch[p]);
        if (fluidMeshMotion::meridian(x[p]).y() < rTol) rough.y() = 0;   // on the axis
        worst = max(worst, mag(rough));
        if (active())
        {
            const vector2D m(fluidMeshMotion::meridian(x[p]) + omega_*rough);
            moved[p] = motion.onWedge(p, m.x(), m.y());
        }
    }
    x = moved;
    if (active()) cells_.alignTwins(x, motion);
    return worst;
}
