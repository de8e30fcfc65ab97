#include "membraneCellVolumes.H"
#include "fluidMeshMotion.H"
#include "wedgePolyPatch.H"

Foam::scalar Foam::membraneCellVolumes::moment
(
    const labelList& poly,
    const UList<vector2D>& m
)
{
    // int r dA = 1/6 sum_i (x_i r_j - x_j r_i)(r_i + r_j), j = i + 1
    scalar sum = 0;
    forAll(poly, i)
    {
        const vector2D& a = m[poly[i]];
        const vector2D& b = m[poly[poly.fcIndex(i)]];
        sum += (a.x()*b.y() - b.x()*a.y())*(a.y() + b.y());
    }
    return sum/6;
}


Foam::vector2D Foam::membraneCellVolumes::momentGradient
(
    const vector2D& prev,
    const vector2D& self,
    const vector2D& next
)
{
    const scalar sNext = self.y() + next.y(), sPrev = prev.y() + self.y();
    const scalar cNext = self.x()*next.y() - next.x()*self.y();
    const scalar cPrev = prev.x()*self.y() - self.x()*prev.y();
    return vector2D
    (
        (next.y()*sNext - prev.y()*sPrev)/6,
        (-next.x()*sNext + prev.x()*sPrev + cNext + cPrev)/6
    );
}


Foam::membraneCellVolumes::membraneCellVolumes
(
    const fvMesh& mesh,
    const membraneSolid& solid,
    const pointField& initialPoints
)
:
    mesh_(mesh),
    frontTwin_(identity(mesh.nPoints()))
{
    // Front plane: the wedge patch with z > 0 (any one of the two will do,
    // as long as it is the same for every cell)
    label front = -1;
    for (const polyPatch& pp : mesh.boundaryMesh())
    {
        if (isA<wedgePolyPatch>(pp) && pp.size() && gAverage(pp.faceCentres()).z() > 0)
        {
            front = pp.index();
        }
    }
    if (front < 0)
    {
        FatalErrorInFunction
            << "no wedge patch with z > 0: rbcFoam needs a wedge mesh"
            << exit(FatalError);
    }
    const polyPatch& fp = mesh.boundaryMesh()[front];

    List<vector2D> m(initialPoints.size());
    forAll(initialPoints, i) m[i] = fluidMeshMotion::meridian(initialPoints[i]);

    DynamicList<labelList> polys;
    DynamicList<label> cells;
    DynamicList<scalar> moments;
    for (const label celli : solid.isMembraneCell())
    {
        for (const label facei : mesh.cells()[celli])
        {
            if (facei >= fp.start() && facei < fp.start() + fp.size())
            {
                polys.append(mesh.faces()[facei]);
                cells.append(celli);
                moments.append(moment(polys.last(), m));
                break;
            }
        }
    }
    polygons_.transfer(polys);
    cells_.transfer(cells);
    moment0_.transfer(moments);

    // Back points: the edge-neighbour at the same meridian position
    bitSet isFront(mesh.nPoints());
    isFront.set(fp.meshPoints());
    const scalar tol = 1e-9*mesh.bounds().mag();
    for (const label pointi : solid.isMembranePoint())
    {
        if (isFront.test(pointi)) continue;
        for (const label nb : mesh.pointPoints()[pointi])
        {
            if (isFront.test(nb) && mag(m[nb] - m[pointi]) < tol)
            {
                frontTwin_[pointi] = nb;
                break;
            }
        }
    }
}


Foam::scalar Foam::membraneCellVolumes::apply
(
    pointField& x,
    const fluidMeshMotion& motion
) const
{
    if (polygons_.empty()) return 0;

    List<vector2D> m(x.size());
    forAll(x, i) m[i] = fluidMeshMotion::meridian(x[i]);

    // axis points (r = 0 on the initial mesh) only move along the axis
    const scalar rTol = 1e-9*mesh_.bounds().mag();
    auto onAxis = [&](label p) { return m[p].y() < rTol; };

    scalar firstError = 0;
    for (label sweep = 0; sweep < 100; ++sweep)
    {
        scalar worst = 0;
        forAll(polygons_, c)
        {
            const labelList& poly = polygons_[c];
            const scalar error = moment(poly, m) - moment0_[c];
            worst = max(worst, mag(error)/mag(moment0_[c]));

            // gradient of int r dA with respect to each vertex
            List<vector2D> g(poly.size());
            scalar g2 = 0;
            forAll(poly, i)
            {
                g[i] = momentGradient
                (
                    m[poly[poly.rcIndex(i)]], m[poly[i]], m[poly[poly.fcIndex(i)]]
                );
                if (onAxis(poly[i])) g[i].y() = 0;
                g2 += magSqr(g[i]);
            }
            if (g2 < VSMALL) continue;
            forAll(poly, i)
            {
                m[poly[i]] -= (error/g2)*g[i];
            }
        }
        if (sweep == 0) firstError = worst;
        if (worst < 1e-10) break;
    }

    for (const labelList& poly : polygons_)
    {
        for (const label p : poly)
        {
            x[p] = motion.onWedge(p, m[p].x(), m[p].y());
        }
    }
    alignTwins(x, motion);
    return firstError;
}


void Foam::membraneCellVolumes::alignTwins
(
    pointField& x,
    const fluidMeshMotion& motion
) const
{
    forAll(x, p)
    {
        const label f = frontTwin_[p];
        if (f != p)
        {
            const vector2D m(fluidMeshMotion::meridian(x[f]));
            x[p] = motion.onWedge(p, m.x(), m.y());
        }
    }
}
