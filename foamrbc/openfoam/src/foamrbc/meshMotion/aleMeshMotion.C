#include "aleMeshMotion.H"
#include "addToRunTimeSelectionTable.H"
#include "fixedNormalSlipFvPatchFields.H"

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
        auto* wallField = isA<fixedNormalSlipFvPatchVectorField>
        (
            displacement_.boundaryField()[patchi]
        )
          ? &refCast<fixedNormalSlipFvPatchVectorField>(displacement_.boundaryFieldRef()[patchi])
          : nullptr;
        if (!wallField) continue;   // a pinned wall (meshMotion.fixedPatches)
        const label start = mesh_.boundary()[patchi].patch().start();
        const vectorField dInternal(wallField->patchInternalField());
        vectorField values(wallField->size(), Zero);
        forAll(values, facei)
        {
            const point c0(faces[start + facei].centre(points0_));
            const vector2D m0(meridian(c0));
            if (m0.y() > VSMALL)
            {
                const vector dir(0, c0.y()/m0.y(), c0.z()/m0.y());
                values[facei] =
                (
                    initialWallRadius(m0.x() + dInternal[facei].x())
                  - initialWallRadius(m0.x())
                )*dir;
            }
        }
        wallField->fixedValue() = values;
    }
}
