#include "neoHookean.H"
#include "addToRunTimeSelectionTable.H"

namespace Foam
{
namespace mechanicalLaws
{
    defineTypeNameAndDebug(neoHookean, 0);
    addToRunTimeSelectionTable(mechanicalLaw, neoHookean, dictionary);
}
}


Foam::mechanicalLaws::neoHookean::neoHookean(const dictionary& dict)
:
    mechanicalLaw(dict),
    G0_(readModulus("G0", false))
{}
