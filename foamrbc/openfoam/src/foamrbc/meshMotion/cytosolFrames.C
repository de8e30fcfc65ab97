#include "cytosolFrames.H"
#include "fluidMeshMotion.H"
#include "membraneLayer.H"

namespace
{
    using Foam::membraneLayer;
    Foam::vector2D across(const Foam::vector2D& t) { return membraneLayer::across(t); }
}


Foam::cytosolFrames::cytosolFrames
(
    const fvMesh& mesh,
    const membraneSolid& solid,
    const pointField& points0,
    const bitSet& excluded
)
:
    isPlaced_(mesh.nPoints())
{
    if (Pstream::parRun())
    {
        FatalErrorInFunction
            << "membraneProperties: meshMotion.cytosolPlacement frames runs serial"
            << " only (a segment's frame needs both of its points); run without"
            << " it in parallel" << exit(FatalError);
    }
    const bitSet& isMembranePoint = solid.isMembranePoint();

    labelList zone(mesh.nCells(), -1);
    for (label k = 0; k < solid.nRedCells(); ++k)
    {
        for (const label c : solid.cytosolCells(k))
        {
            zone[c] = k;
            cells_.append(c);
        }
    }

    // each red cell's inner surface: the bands' segments on its cytosol's side
    List<DynamicList<label>> segA(solid.nRedCells()), segB(solid.nRedCells());
    {
        DynamicList<label> a, b, segZone;
        membraneLayer::bandSegments(mesh, solid, points0, zone, a, b, segZone);
        forAll(a, s)
        {
            if (segZone[s] < 0) continue;
            segA[segZone[s]].append(a[s]);
            segB[segZone[s]].append(b[s]);
        }
    }
    labelList segStart(solid.nRedCells() + 1, 0);
    forAll(segA, k)
    {
        segStart[k + 1] = segStart[k] + segA[k].size();
        segmentA_.append(segA[k]);
        segmentB_.append(segB[k]);
    }

    // the placed points: every point of a cytosol cell that is not a
    // membrane point, with its red cell
    labelList pointZone(mesh.nPoints(), -1);
    const labelListList& cellPoints = mesh.cellPoints();
    for (const label c : cells_)
    {
        for (const label p : cellPoints[c])
        {
            if (isMembranePoint.test(p) || excluded.test(p)) continue;
            isPlaced_.set(p);
            pointZone[p] = zone[c];
        }
    }
    points_ = isPlaced_.toc();

    scalar h = GREAT;
    forAll(segmentA_, s)
    {
        h = min
        (
            h,
            mag
            (
                fluidMeshMotion::meridian(points0[segmentB_[s]])
              - fluidMeshMotion::meridian(points0[segmentA_[s]])
            )
        );
    }

    first_.setSize(points_.size());
    count_.setSize(points_.size());
    segmentFirst_.setSize(points_.size());
    DynamicList<scalar> fraction, weight;
    DynamicList<vector2D> offset;
    forAll(points_, i)
    {
        const label k = pointZone[points_[i]];
        first_[i] = fraction.size();
        count_[i] = segStart[k + 1] - segStart[k];
        segmentFirst_[i] = segStart[k];
        const vector2D P(fluidMeshMotion::meridian(points0[points_[i]]));
        scalar sum = 0;
        for (label s = segStart[k]; s < segStart[k + 1]; ++s)
        {
            const vector2D A(fluidMeshMotion::meridian(points0[segmentA_[s]]));
            const vector2D AB(fluidMeshMotion::meridian(points0[segmentB_[s]]) - A);
            const scalar L = mag(AB);
            const vector2D T(AB/L);
            const scalar t = min(max(((P - A) & AB)/sqr(L), 0.0), 1.0);
            const vector2D o(P - A - t*AB);
            fraction.append(t);
            offset.append(vector2D(o & T, o & across(T)));
            // the weight's regularisation h/2 keeps a point next to a segment
            // from being that segment's alone, so the frames of neighbouring
            // segments blend where the surface turns (offline: h/20 and 2h
            // both placed worse cytosols, docs/decisions/mesh-motion.md)
            const scalar w = L/sqr(mag(o) + 0.5*h);
            weight.append(w);
            sum += w;
        }
        for (label j = first_[i]; j < weight.size(); ++j) weight[j] /= sum;
    }
    fraction_.transfer(fraction);
    offset_.transfer(offset);
    weight_.transfer(weight);
    Info<< "cytosolFrames: " << points_.size() << " cytosol points placed from "
        << segmentA_.size() << " inner surface segments" << endl;
}


Foam::List<Foam::vector2D> Foam::cytosolFrames::positions
(
    const pointField& membranePositions
) const
{
    // each segment's current frame, once
    List<vector2D> A(segmentA_.size()), AB(segmentA_.size()), T(segmentA_.size());
    forAll(segmentA_, s)
    {
        A[s] = fluidMeshMotion::meridian(membranePositions[segmentA_[s]]);
        AB[s] = fluidMeshMotion::meridian(membranePositions[segmentB_[s]]) - A[s];
        T[s] = AB[s]/max(mag(AB[s]), VSMALL);
    }
    List<vector2D> x(points_.size(), vector2D::zero);
    forAll(points_, i)
    {
        // the point's own red cell's segments are consecutive
        for (label j = first_[i]; j < first_[i] + count_[i]; ++j)
        {
            const label s = segmentFirst_[i] + j - first_[i];
            x[i] +=
                weight_[j]
               *(A[s] + fraction_[j]*AB[s] + offset_[j].x()*T[s] + offset_[j].y()*across(T[s]));
        }
    }
    return x;
}
