#include "mechanicalLaw.H"

namespace Foam
{
    defineTypeNameAndDebug(mechanicalLaw, 0);
    defineRunTimeSelectionTable(mechanicalLaw, dictionary);
}


Foam::mechanicalLaw::mechanicalLaw(const dictionary& dict)
:
    dict_(dict),
    areaModulus_(dict.found("areaModulus") ? readModulus("areaModulus", true) : 0)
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


Foam::scalar Foam::mechanicalLaw::areaStretch(const tensor& F, const vector& N)
{
    const scalar J = det(F);
    // Fbar^-T N = J^(1/3) F^-T N
    return cbrt(max(J, SMALL))*mag(inv(F).T() & N);
}


Foam::symmTensor Foam::mechanicalLaw::stress(const tensor& F, const vector& N) const
{
    const scalar J = det(F);
    const symmTensor Bbar(pow(max(J, SMALL), -2.0/3.0)*symm(F & F.T()));
    symmTensor tau(2*W1(tr(Bbar))*dev(Bbar));
    if (areaModulus_ > 0)
    {
        const vector m(inv(F).T() & N);
        const scalar Js = cbrt(max(J, SMALL))*mag(m);
        const vector n(m/max(mag(m), VSMALL));
        tau -= areaModulus_*(Js - 1)*Js*dev(sqr(n));
    }
    return tau;
}


Foam::scalar Foam::mechanicalLaw::secantModulus(const tensor& F, const vector& N) const
{
    const scalar shear = 2*W1(isochoricI1(F));
    if (areaModulus_ <= 0)
    {
        return shear;
    }
    return shear + areaModulus_*(2*areaStretch(F, N) - 1)/3;
}
