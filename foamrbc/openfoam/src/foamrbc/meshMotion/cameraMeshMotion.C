#include "cameraMeshMotion.H"
#include "fvm.H"
#include "volPointInterpolation.H"
#include "wedgeFvPatch.H"
#include "wallFvPatch.H"
#include "addToRunTimeSelectionTable.H"
#include "fixedNormalSlipFvPatchFields.H"

namespace Foam
{
    defineTypeNameAndDebug(cameraMeshMotion, 0);
    addToRunTimeSelectionTable(fluidMeshMotion, cameraMeshMotion, dictionary);
}


Foam::cameraMeshMotion::cameraMeshMotion
(
    fvMesh& mesh,
    const membraneSolid& solid,
    const dictionary& cameraDict
)
:
    fluidMeshMotion(mesh, solid, "cameraBearing", "fixedNormalSlip"),
    windowStart_(cameraDict.get<scalar>("windowStart")),
    capillaryEnd_(cameraDict.getOrDefault<scalar>("capillaryEnd", GREAT)),
    referencePosition_(position(points0_))
{
    const List<vector2D> table(cameraDict.get<List<vector2D>>("profile"));
    if (table.size() < 2)
    {
        FatalIOErrorInFunction(cameraDict)
            << "cameraProperties: profile has " << table.size()
            << " (x R) rows; it needs at least 2" << exit(FatalIOError);
    }
    profileX_.setSize(table.size());
    profileR_.setSize(table.size());
    forAll(table, i)
    {
        profileX_[i] = table[i].x();
        profileR_[i] = table[i].y();
        if (profileR_[i] <= 0 || (i > 0 && profileX_[i] <= profileX_[i - 1]))
        {
            FatalIOErrorInFunction(cameraDict)
                << "cameraProperties: profile row " << i << " " << table[i]
                << ": R must be > 0 and x strictly increasing" << exit(FatalIOError);
        }
    }
    if (fixedPatches_.size())
    {
        FatalIOErrorInFunction(solid.dict())
            << "membraneProperties: meshMotion.fixedPatches pins points in the lab frame;"
            << " the camera frame moves every point (use frame ale)" << exit(FatalIOError);
    }
    Info<< "cameraMeshMotion: reference camera position " << referencePosition_
        << " m, window shift " << windowShift(mesh.points()) << " m, profile "
        << profileX_.first() << " .. " << profileX_.last() << " m ("
        << table.size() << " rows)" << endl;
}


Foam::scalar Foam::cameraMeshMotion::capillaryRadius(scalar x) const
{
    return interpolate(profileX_, profileR_, x);
}


Foam::scalar Foam::cameraMeshMotion::position(const pointField& points) const
{
    scalar sum = 0;
    label n = 0;
    for (const label pointi : solid_.isMembranePoint())
    {
        sum += points[pointi].x();
        ++n;
    }
    return sum/max(n, 1);
}


Foam::scalar Foam::cameraMeshMotion::windowShift(const pointField& points) const
{
    const label inlet = mesh_.boundaryMesh().findPatchID("inlet");
    scalar x = GREAT;
    if (inlet >= 0)
    {
        for (const label pointi : mesh_.boundaryMesh()[inlet].meshPoints())
        {
            x = min(x, points[pointi].x());
        }
    }
    else
    {
        x = gMin(points.component(vector::X)());
    }
    return x - windowStart_;
}


Foam::scalar Foam::cameraMeshMotion::outletPosition(const pointField& points) const
{
    scalar outlet = -GREAT;
    for (const point& pt : points)
    {
        outlet = max(outlet, pt.x());
    }
    return returnReduce(outlet, maxOp<scalar>());
}


bool Foam::cameraMeshMotion::reachedEnd(const pointField& points) const
{
    return outletPosition(points) >= capillaryEnd_;
}


void Foam::cameraMeshMotion::record
(
    stepInfo& info,
    const pointField& pointsStart,
    scalar dt
) const
{
    info.cameraPosition = position(mesh_.points());
    info.cameraVelocity = (info.cameraPosition - position(pointsStart))/dt;
    info.cameraShift = windowShift(mesh_.points());
    info.windowLength = outletPosition(mesh_.points()) - (windowStart_ + info.cameraShift);

    const scalar translation = info.cameraPosition - position(pointsStart);
    // root mean square over the membrane points: the largest single point's
    // deviation is the hourglass control's and the projections' tangential
    // adjustments, which are a sizeable fraction of the step while the
    // cells' shapes and spacing hardly change
    // (docs/decisions/solver-history.md)
    scalar sumSqr = 0;
    label n = 0;
    for (const label pointi : solid_.isMembranePoint())
    {
        const vector step(mesh_.points()[pointi] - pointsStart[pointi]);
        sumSqr += magSqr(step - vector(translation, 0, 0));
        ++n;
    }
    info.rigidDeviation = Foam::sqrt(sumSqr/max(n, 1))/max(mag(translation), VSMALL);
}


Foam::scalar Foam::cameraMeshMotion::wallRadiusVariation
(
    scalar xStart,
    scalar xEnd
) const
{
    // the profile is piecewise linear: its extremes over the range are at
    // the range's ends or at table points inside it
    scalar rMin = min(capillaryRadius(xStart), capillaryRadius(xEnd));
    scalar rMax = max(capillaryRadius(xStart), capillaryRadius(xEnd));
    forAll(profileX_, i)
    {
        if (profileX_[i] > xStart && profileX_[i] < xEnd)
        {
            rMin = min(rMin, profileR_[i]);
            rMax = max(rMax, profileR_[i]);
        }
    }
    return (rMax - rMin)/max(rMax, VSMALL);
}


Foam::scalar Foam::cameraMeshMotion::translation
(
    const pointField& membranePositions
) const
{
    // the membrane's mean axial displacement from the reference mesh
    return position(membranePositions) - referencePosition_;
}


void Foam::cameraMeshMotion::setWallDisplacement(scalar s)
{
    // Wall faces: the normal part of the radial bearing that takes the
    // reference wall to the local radius at the same camera-frame axial
    // position x0 (the face's position on the reference mesh: the current
    // face centre is at x0 + the previous shift, and taking it for x0 counted
    // the shift twice, which pulled the fluid next to the wall towards a
    // constriction up to a window ahead of it and wore the mesh there);
    // the tangential part is free (wall points slide along it)
    const faceList& faces = mesh_.faces();
    for (const label patchi : wallPatches_)
    {
        const vectorField& Cf = mesh_.boundary()[patchi].Cf();
        const label start = mesh_.boundary()[patchi].patch().start();
        vectorField values(Cf.size(), Zero);
        forAll(Cf, facei)
        {
            const vector2D m(meridian(Cf[facei]));
            if (m.y() > VSMALL)
            {
                const vector dir(0, Cf[facei].y()/m.y(), Cf[facei].z()/m.y());
                const scalar x0 = faces[start + facei].centre(points0_).x();
                values[facei] = (capillaryRadius(x0 + s) - initialWallRadius(x0))*dir;
            }
        }
        refCast<fixedNormalSlipFvPatchVectorField>
        (
            displacement_.boundaryFieldRef()[patchi]
        ).fixedValue() = values;
    }
}


Foam::string Foam::cameraMeshMotion::endReason() const
{
    return
        "the camera window's outlet reached the capillary's end x = "
      + Foam::name(capillaryEnd_) + " m";
}
