#include "yeoh.H"
#include "addToRunTimeSelectionTable.H"

namespace Foam
{
namespace mechanicalLaws
{
    defineTypeNameAndDebug(yeoh, 0);
    addToRunTimeSelectionTable(mechanicalLaw, yeoh, dictionary);
}
}


Foam::mechanicalLaws::yeoh::yeoh(const dictionary& dict)
:
    mechanicalLaw(dict),
    G0_(readModulus("G0", false)),
    C_(readModulus("C", true))
{}
