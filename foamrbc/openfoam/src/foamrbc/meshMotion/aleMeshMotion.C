#include "aleMeshMotion.H"
#include "addToRunTimeSelectionTable.H"
#include "directionMixedFvPatchFields.H"

namespace Foam
{
    defineTypeNameAndDebug(aleMeshMotion, 0);
    addToRunTimeSelectionTable(fluidMeshMotion, aleMeshMotion, dictionary);
}


void Foam::aleMeshMotion::setWallDisplacement(scalar)
{
    const faceList& faces = mesh_.faces();
    for (const label patchi : wallPatches_)
    {
        if (!isA<directionMixedFvPatchVectorField>(displacement_.boundaryField()[patchi]))
        {
            continue;   // a pinned wall (meshMotion.fixedPatches)
        }
        auto& wall =
            refCast<directionMixedFvPatchVectorField>(displacement_.boundaryFieldRef()[patchi]);
        const label start = mesh_.boundary()[patchi].patch().start();
        const vectorField dInternal(wall.patchInternalField());
        forAll(wall, facei)
        {
            const point c0(faces[start + facei].centre(points0_));
            const vector2D m0(meridian(c0));
            const vector dir =
                m0.y() > VSMALL ? vector(0, c0.y()/m0.y(), c0.z()/m0.y()) : vector(0, 1, 0);
            const scalar dR =
                initialWallRadius(m0.x() + dInternal[facei].x()) - initialWallRadius(m0.x());
            wall.refValue()[facei] = dR*dir;
            wall.refGrad()[facei] = Zero;
            wall.valueFraction()[facei] = sqr(dir);
        }
        wall.evaluate();
    }
}
