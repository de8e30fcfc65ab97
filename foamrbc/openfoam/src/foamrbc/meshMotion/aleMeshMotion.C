#include "aleMeshMotion.H"
#include "addToRunTimeSelectionTable.H"

namespace Foam
{
    defineTypeNameAndDebug(aleMeshMotion, 0);
    addToRunTimeSelectionTable(fluidMeshMotion, aleMeshMotion, dictionary);
}
