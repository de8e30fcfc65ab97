#include "membraneHourglass.H"
#include "membraneMeshMotion.H"
#include "vector2DField.H"

Foam::membraneHourglass::membraneHourglass
(
    const membraneCellVolumes& cells,
    scalar omega
)
:
    cells_(cells),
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
    const membraneMeshMotion& motion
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
            xMean += membraneMeshMotion::meridian(x[p]);
            XMean += membraneMeshMotion::meridian(X[p]);
        }
        xMean /= poly.size();
        XMean /= poly.size();

        // G = (sum dx dX^T)(sum dX dX^T)^-1, in 2x2 components
        scalar XX = 0, XR = 0, RR = 0, xX = 0, xR = 0, rX = 0, rR = 0;
        for (const label p : poly)
        {
            const vector2D dX(membraneMeshMotion::meridian(X[p]) - XMean);
            const vector2D dx(membraneMeshMotion::meridian(x[p]) - xMean);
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
            const vector2D dX(membraneMeshMotion::meridian(X[p]) - XMean);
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
    scalar worst = 0;
    forAll(count, p)
    {
        if (!count[p]) continue;
        const vector2D m(membraneMeshMotion::meridian(x[p]));
        vector2D mismatch(predicted[p]/count[p] - m);
        if (m.y() < rTol) mismatch.y() = 0;     // axis points stay on the axis
        worst = max(worst, mag(mismatch));
        if (active())
        {
            const vector2D moved(m + omega_*mismatch);
            x[p] = motion.onWedge(p, moved.x(), moved.y());
        }
    }
    if (active()) cells_.alignTwins(x, motion);
    return worst;
}
