#include "membraneLayer.H"
#include "fluidMeshMotion.H"

Foam::membraneLayer::membraneLayer
(
    const fvMesh& mesh,
    const membraneSolid& solid,
    const pointField& points0,
    const bitSet& excluded,
    const bool plasma,
    const bool cytosol
)
:
    isLayerPoint_(mesh.nPoints())
{
    if (Pstream::parRun())
    {
        FatalErrorInFunction
            << "membraneProperties: meshMotion.attachedLayer runs serial only"
            << " (a band segment's frame needs both of its points); run without"
            << " it in parallel" << exit(FatalError);
    }
    const bitSet& isMembraneCell = solid.isMembraneCell();
    const bitSet& isMembranePoint = solid.isMembranePoint();

    // the fluid zone of each cell: -1 the plasma, k the cytosol of cell k
    labelList zone(mesh.nCells(), -1);
    for (label k = 0; k < solid.nRedCells(); ++k)
    {
        for (const label c : solid.cytosolCells(k)) zone[c] = k;
    }

    DynamicList<label> segA, segB, segZone;
    bandSegments(mesh, solid, points0, zone, segA, segB, segZone);

    // the ring: fluid points of fluid cells that touch a band
    labelList pointZone(mesh.nPoints(), -2);
    const labelListList& cellPoints = mesh.cellPoints();
    DynamicList<label> touching;
    forAll(cellPoints, celli)
    {
        if (isMembraneCell.test(celli)) continue;
        if ((zone[celli] < 0 && !plasma) || (zone[celli] >= 0 && !cytosol)) continue;
        bool touches = false;
        for (const label p : cellPoints[celli]) touches = touches || isMembranePoint.test(p);
        if (!touches) continue;
        touching.append(celli);
        for (const label p : cellPoints[celli])
        {
            if (isMembranePoint.test(p) || excluded.test(p)) continue;
            isLayerPoint_.set(p);
            pointZone[p] = zone[celli];
        }
    }
    for (const label celli : touching)
    {
        bool held = true;
        for (const label p : cellPoints[celli])
        {
            held = held && (isMembranePoint.test(p) || isLayerPoint_.test(p));
        }
        if (held) cells_.append(celli);
    }

    points_ = isLayerPoint_.toc();
    segmentA_.setSize(points_.size(), -1);
    segmentB_.setSize(points_.size(), -1);
    fraction_.setSize(points_.size(), 0);
    offset_.setSize(points_.size(), vector2D::zero);
    forAll(points_, i)
    {
        const vector2D P(fluidMeshMotion::meridian(points0[points_[i]]));
        scalar best = GREAT;
        forAll(segA, s)
        {
            if (segZone[s] != pointZone[points_[i]]) continue;
            const vector2D A(fluidMeshMotion::meridian(points0[segA[s]]));
            const vector2D AB(fluidMeshMotion::meridian(points0[segB[s]]) - A);
            const scalar t = min(max(((P - A) & AB)/magSqr(AB), 0.0), 1.0);
            const scalar d = magSqr(P - A - t*AB);
            if (d < best)
            {
                best = d;
                segmentA_[i] = segA[s];
                segmentB_[i] = segB[s];
                fraction_[i] = t;
                const vector2D T(AB/mag(AB));
                const vector2D o(P - A - t*AB);
                offset_[i] = vector2D(o & T, o & across(T));
            }
        }
        if (segmentA_[i] < 0)
        {
            FatalErrorInFunction
                << "point " << points_[i] << " of the ring around a membrane"
                << " has no band segment on its side" << exit(FatalError);
        }
    }
    Info<< "membraneLayer: " << points_.size() << " points and " << cells_.size()
        << " cells move with the bands' " << segA.size() << " surface segments" << endl;
}


void Foam::membraneLayer::bandSegments
(
    const fvMesh& mesh,
    const membraneSolid& solid,
    const pointField& points0,
    const labelList& zone,
    DynamicList<label>& segA,
    DynamicList<label>& segB,
    DynamicList<label>& segZone
)
{
    const bitSet& isMembraneCell = solid.isMembraneCell();
    const scalar tol = 1e-9*mesh.bounds().mag();
    for (label facei = 0; facei < mesh.nInternalFaces(); ++facei)
    {
        const label own = mesh.faceOwner()[facei];
        const label nei = mesh.faceNeighbour()[facei];
        if (isMembraneCell.test(own) == isMembraneCell.test(nei)) continue;
        const face& f = mesh.faces()[facei];
        const label a = f[0];
        label b = -1;
        for (const label p : f)
        {
            if (mag(fluidMeshMotion::meridian(points0[p]) - fluidMeshMotion::meridian(points0[a])) > tol)
            {
                b = p;
                break;
            }
        }
        if (b < 0) continue;
        segA.append(a);
        segB.append(b);
        segZone.append(zone[isMembraneCell.test(own) ? nei : own]);
    }
}


Foam::List<Foam::vector2D> Foam::membraneLayer::positions
(
    const pointField& membranePositions
) const
{
    List<vector2D> x(points_.size());
    forAll(points_, i)
    {
        const vector2D A(fluidMeshMotion::meridian(membranePositions[segmentA_[i]]));
        const vector2D AB(fluidMeshMotion::meridian(membranePositions[segmentB_[i]]) - A);
        const vector2D T(AB/max(mag(AB), VSMALL));
        x[i] = A + fraction_[i]*AB + offset_[i].x()*T + offset_[i].y()*across(T);
    }
    return x;
}
