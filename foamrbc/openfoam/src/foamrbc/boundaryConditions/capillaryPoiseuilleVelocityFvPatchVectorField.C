#include "capillaryPoiseuilleVelocityFvPatchVectorField.H"
#include "addToRunTimeSelectionTable.H"
#include "volFields.H"
#include "mathematicalConstants.H"

Foam::capillaryPoiseuilleVelocityFvPatchVectorField::
capillaryPoiseuilleVelocityFvPatchVectorField
(
    const fvPatch& p,
    const DimensionedField<vector, volMesh>& iF
)
:
    fixedValueFvPatchVectorField(p, iF),
    flowRate_(0)
{}


Foam::capillaryPoiseuilleVelocityFvPatchVectorField::
capillaryPoiseuilleVelocityFvPatchVectorField
(
    const fvPatch& p,
    const DimensionedField<vector, volMesh>& iF,
    const dictionary& dict
)
:
    fixedValueFvPatchVectorField(p, iF, dict, false),
    flowRate_(dict.get<scalar>("flowRate"))
{
    if (flowRate_ < 0)
    {
        FatalIOErrorInFunction(dict)
            << "capillaryPoiseuilleVelocity on patch " << p.name()
            << ": flowRate = " << flowRate_ << " must be >= 0 [m^3/s]"
            << exit(FatalIOError);
    }
    fvPatchVectorField::operator=(poiseuilleValues());
}


Foam::capillaryPoiseuilleVelocityFvPatchVectorField::
capillaryPoiseuilleVelocityFvPatchVectorField
(
    const capillaryPoiseuilleVelocityFvPatchVectorField& ptf,
    const fvPatch& p,
    const DimensionedField<vector, volMesh>& iF,
    const fvPatchFieldMapper& mapper
)
:
    fixedValueFvPatchVectorField(ptf, p, iF, mapper),
    flowRate_(ptf.flowRate_)
{}


Foam::capillaryPoiseuilleVelocityFvPatchVectorField::
capillaryPoiseuilleVelocityFvPatchVectorField
(
    const capillaryPoiseuilleVelocityFvPatchVectorField& ptf
)
:
    fixedValueFvPatchVectorField(ptf),
    flowRate_(ptf.flowRate_)
{}


Foam::capillaryPoiseuilleVelocityFvPatchVectorField::
capillaryPoiseuilleVelocityFvPatchVectorField
(
    const capillaryPoiseuilleVelocityFvPatchVectorField& ptf,
    const DimensionedField<vector, volMesh>& iF
)
:
    fixedValueFvPatchVectorField(ptf, iF),
    flowRate_(ptf.flowRate_)
{}


Foam::tmp<Foam::vectorField>
Foam::capillaryPoiseuilleVelocityFvPatchVectorField::poiseuilleValues() const
{
    const polyPatch& pp = patch().patch();
    const pointField& pts = pp.localPoints();
    auto radius = [](const point& x) { return Foam::sqrt(sqr(x.y()) + sqr(x.z())); };

    scalar R = 0;
    for (const point& x : pts) R = max(R, radius(x));
    reduce(R, maxOp<scalar>());

    tmp<vectorField> tvalues(new vectorField(pp.size(), Zero));
    if (R <= VSMALL) return tvalues;
    vectorField& values = tvalues.ref();
    const scalar meanVelocity = flowRate_/(constant::mathematical::pi*sqr(R));
    const vectorField nf(patch().nf());
    forAll(pp, facei)
    {
        scalar r1 = GREAT, r2 = 0;
        for (const label pointi : pp.localFaces()[facei])
        {
            r1 = min(r1, radius(pts[pointi]));
            r2 = max(r2, radius(pts[pointi]));
        }
        const scalar u = 2*meanVelocity*(1 - 0.5*(sqr(r1) + sqr(r2))/sqr(R));
        values[facei] = vector(sign(nf[facei].x())*u, 0, 0);
    }
    return tvalues;
}


void Foam::capillaryPoiseuilleVelocityFvPatchVectorField::updateCoeffs()
{
    if (updated()) return;
    operator==(poiseuilleValues());
    fixedValueFvPatchVectorField::updateCoeffs();
}


void Foam::capillaryPoiseuilleVelocityFvPatchVectorField::write(Ostream& os) const
{
    fvPatchVectorField::write(os);
    os.writeEntry("flowRate", flowRate_);
    writeEntry("value", os);
}


namespace Foam
{
    makePatchTypeField
    (
        fvPatchVectorField,
        capillaryPoiseuilleVelocityFvPatchVectorField
    );
}
