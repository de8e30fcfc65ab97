#include "mechanicalLaw.H"

namespace Foam
{
    defineTypeNameAndDebug(mechanicalLaw, 0);
    defineRunTimeSelectionTable(mechanicalLaw, dictionary);
}


Foam::mechanicalLaw::mechanicalLaw(const dictionary& dict)
:
    dict_(dict)
{}


Foam::scalar Foam::mechanicalLaw::readModulus
(
    const word& name,
    bool allowZero
) const
{
    if (!dict_.found(name))
    {
        FatalIOErrorInFunction(dict_)
            << "mechanical law '" << type() << "' needs the entry '" << name
            << "' [Pa]" << exit(FatalIOError);
    }
    const scalar value = dict_.get<scalar>(name);
    if (value < 0 || (!allowZero && value == 0))
    {
        FatalIOErrorInFunction(dict_)
            << "mechanical law '" << type() << "': entry '" << name
            << "' = " << value << " is not allowed; it must be "
            << (allowZero ? ">= 0" : "> 0") << " [Pa]" << exit(FatalIOError);
    }
    return value;
}


Foam::autoPtr<Foam::mechanicalLaw> Foam::mechanicalLaw::New
(
    const dictionary& dict
)
{
    const word lawType(dict.get<word>("type"));
    auto cstrIter = dictionaryConstructorTablePtr_->cfind(lawType);
    if (!cstrIter.found())
    {
        FatalIOErrorInFunction(dict)
            << "Unknown mechanical law type '" << lawType
            << "'; valid types: " << dictionaryConstructorTablePtr_->sortedToc()
            << exit(FatalIOError);
    }
    return autoPtr<mechanicalLaw>(cstrIter()(dict));
}


Foam::scalar Foam::mechanicalLaw::isochoricI1(const tensor& F)
{
    const scalar J = det(F);
    return pow(max(J, SMALL), -2.0/3.0)*tr(F & F.T());
}


Foam::symmTensor Foam::mechanicalLaw::stress(const tensor& F) const
{
    const scalar J = det(F);
    const symmTensor Bbar(pow(max(J, SMALL), -2.0/3.0)*symm(F & F.T()));
    return 2*W1(tr(Bbar))*dev(Bbar);
}
