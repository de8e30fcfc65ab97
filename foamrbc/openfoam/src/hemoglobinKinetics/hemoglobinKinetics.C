/*---------------------------------------------------------------------------*\
    hemoglobinKinetics — part of foamrbc
\*---------------------------------------------------------------------------*/

#include "hemoglobinKinetics.H"
#include "scalarMatrices.H"
#include "HashSet.H"

#include <cmath>
#include <limits>

// * * * * * * * * * * * * * * Static Data Members * * * * * * * * * * * * * //

namespace Foam
{
    defineTypeNameAndDebug(hemoglobinKinetics, 0);
}

// The rounding error of a sum of n terms is at most about n eps times the
// sum of their magnitudes; the MWC hemoglobin species take part in 6
// reactions, O2 in 16, so 64 eps covers the worst case with a margin, while
// a state that far from equilibrium moves by less than 64 eps (fastest
// rate/slowest rate, ~1e4 here) of itself, ~1e-10 relative, over any
// interval.
const Foam::scalar Foam::hemoglobinKinetics::stationaryRoundoff_ = 64;


// * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

Foam::string Foam::hemoglobinKinetics::equation(const label r) const
{
    // Written as in the mechanism file; only called once the indices have
    // been checked
    std::string eq(species_[reactantA_[r]]);
    if (reactantB_[r] >= 0)
    {
        eq += " + " + species_[reactantB_[r]];
    }
    eq += " =>";
    if (productA_[r] >= 0)
    {
        eq += " " + species_[productA_[r]];
    }
    if (productB_[r] >= 0)
    {
        eq += (productA_[r] >= 0 ? " + " : " ") + species_[productB_[r]];
    }
    return eq;
}


void Foam::hemoglobinKinetics::readReactions(const dictionary& dict)
{
    const label nR = dict.get<label>("nReactions");
    const label nS = species_.size();
    if (nR < 1)
    {
        FatalIOErrorInFunction(dict)
            << "nReactions must be positive, got " << nR << exit(FatalIOError);
    }

    // Every list has one entry per reaction: a list one short means a
    // reaction lost a coefficient, which must not shift the others
    const char* listNames[] =
        {"reactantA", "reactantB", "productA", "productB"};
    List<labelList> lists(4);
    for (label i = 0; i < 4; ++i)
    {
        lists[i] = dict.get<labelList>(listNames[i]);
        if (lists[i].size() != nR)
        {
            FatalIOErrorInFunction(dict)
                << listNames[i] << " has " << lists[i].size()
                << " entries, nReactions is " << nR << exit(FatalIOError);
        }
        forAll(lists[i], r)
        {
            const label s = lists[i][r];
            // reactantA is the one entry that cannot be empty
            const label lowest = (i == 0 ? 0 : -1);
            if (s < lowest || s >= nS)
            {
                FatalIOErrorInFunction(dict)
                    << listNames[i] << '[' << r << "] = " << s
                    << ": must be a species index " << lowest << ".."
                    << nS - 1 << exit(FatalIOError);
            }
        }
    }
    reactantA_ = lists[0];
    reactantB_ = lists[1];
    productA_ = lists[2];
    productB_ = lists[3];

    const scalarList k(dict.get<scalarList>("rateConstant"));
    if (k.size() != nR)
    {
        FatalIOErrorInFunction(dict)
            << "rateConstant has " << k.size() << " entries, nReactions is "
            << nR << exit(FatalIOError);
    }

    changeStart_.setSize(nR + 1);
    DynamicList<label> changeSpecies;
    DynamicList<scalar> changeCoeff;
    for (label r = 0; r < nR; ++r)
    {
        scalarList change(nS, Zero);
        change[lists[0][r]] -= 1;
        if (lists[1][r] >= 0) change[lists[1][r]] -= 1;
        if (lists[2][r] >= 0) change[lists[2][r]] += 1;
        if (lists[3][r] >= 0) change[lists[3][r]] += 1;

        changeStart_[r] = changeSpecies.size();
        forAll(change, s)
        {
            if (change[s] != 0)
            {
                changeSpecies.append(s);
                changeCoeff.append(change[s]);
            }
        }
    }
    changeStart_[nR] = changeSpecies.size();
    changeSpecies_.transfer(changeSpecies);
    changeCoeff_.transfer(changeCoeff);

    k_ = k;
    forAll(k_, r)
    {
        if (!(k_[r] > 0) || !std::isfinite(k_[r]))
        {
            FatalIOErrorInFunction(dict)
                << "rateConstant[" << r << "] = " << k_[r] << " of reaction "
                << r << " (" << equation(r).c_str() << "): must be positive "
                << "and finite" << exit(FatalIOError);
        }
    }
}


void Foam::hemoglobinKinetics::checkConservation(const dictionary& dict) const
{
    // Closed-volume runs rely on both invariants; a reaction that breaks one
    // is a broken coefficient file, so refuse it instead of integrating it
    forAll(k_, r)
    {
        scalar dTetramer = 0;
        scalar dO2 = 0;
        for (label q = changeStart_[r]; q < changeStart_[r + 1]; ++q)
        {
            const label s = changeSpecies_[q];
            const bool isO2 = (s == o2Index_);
            dTetramer += changeCoeff_[q]*(isO2 ? 0 : 1);
            dO2 += changeCoeff_[q]*(boundO2_[s] + (isO2 ? 1 : 0));
        }
        if (dTetramer != 0 || dO2 != 0)
        {
            FatalIOErrorInFunction(dict)
                << "reaction " << r << " (" << equation(r).c_str()
                << ") changes hemoglobin by " << dTetramer << " and O2 by "
                << dO2 << " per event; both must be conserved"
                << exit(FatalIOError);
        }
    }
}


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::hemoglobinKinetics::hemoglobinKinetics
(
    const dictionary& dict,
    const bool fixedO2
)
:
    ODESystem(),
    species_(dict.get<wordList>("species")),
    o2Index_(dict.get<label>("o2Index")),
    boundO2_(),
    sitesPerTetramer_(0),
    o2Solubility_(dict.subDict("parameters").get<scalar>("beta")),
    fixedO2_(fixedO2),
    net_(species_.size()),
    gross_(species_.size()),
    nDerivatives_(0),
    nJacobians_(0),
    nStationary_(0)
{
    const label nS = species_.size();
    if (nS < 2)
    {
        FatalIOErrorInFunction(dict)
            << "need dissolved O2 and at least one hemoglobin species, got "
            << species_ << exit(FatalIOError);
    }
    {
        wordHashSet unique;
        forAll(species_, s)
        {
            if (!unique.insert(species_[s]))
            {
                FatalIOErrorInFunction(dict)
                    << "species " << species_[s] << " listed twice"
                    << exit(FatalIOError);
            }
        }
    }
    if (o2Index_ < 0 || o2Index_ >= nS)
    {
        FatalIOErrorInFunction(dict)
            << "o2Index " << o2Index_ << " outside 0.." << nS - 1
            << exit(FatalIOError);
    }

    const labelList bound(dict.get<labelList>("boundO2"));
    if (bound.size() != nS)
    {
        FatalIOErrorInFunction(dict)
            << "boundO2 needs one entry per species (" << nS << "), got "
            << bound.size() << exit(FatalIOError);
    }
    boundO2_.setSize(nS);
    forAll(bound, s)
    {
        if (bound[s] < 0 || (s == o2Index_ && bound[s] != 0))
        {
            FatalIOErrorInFunction(dict)
                << "boundO2 of " << species_[s] << " = " << bound[s]
                << ": must be >= 0, and 0 for dissolved O2"
                << exit(FatalIOError);
        }
        boundO2_[s] = bound[s];
        sitesPerTetramer_ = max(sitesPerTetramer_, boundO2_[s]);
    }
    if (sitesPerTetramer_ <= 0)
    {
        FatalIOErrorInFunction(dict)
            << "no species binds O2 (all boundO2 are 0)" << exit(FatalIOError);
    }
    if (!(o2Solubility_ > 0) || !std::isfinite(o2Solubility_))
    {
        FatalIOErrorInFunction(dict)
            << "parameters.beta (O2 solubility, mol/(m3 Pa)) must be "
            << "positive, got " << o2Solubility_ << exit(FatalIOError);
    }

    readReactions(dict);
    checkConservation(dict);
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

Foam::scalar Foam::hemoglobinKinetics::saturation(const scalarField& c) const
{
    scalar bound = 0;
    forAll(species_, s)
    {
        bound += boundO2_[s]*c[s];
    }
    return bound/(sitesPerTetramer_*totalTetramer(c));
}


Foam::scalar Foam::hemoglobinKinetics::totalTetramer(const scalarField& c) const
{
    scalar sum = 0;
    forAll(species_, s)
    {
        if (s != o2Index_)
        {
            sum += c[s];
        }
    }
    return sum;
}


Foam::scalar Foam::hemoglobinKinetics::totalO2(const scalarField& c) const
{
    scalar sum = c[o2Index_];
    forAll(species_, s)
    {
        sum += boundO2_[s]*c[s];
    }
    return sum;
}


Foam::tmp<Foam::scalarField> Foam::hemoglobinKinetics::equilibrium
(
    const scalar p,
    const scalar tetramer
) const
{
    const label n = nEqns();
    tmp<scalarField> tc(new scalarField(n, Zero));
    scalarField& c = tc.ref();
    c[o2Index_] = o2Concentration(p);

    // With O2 fixed the network is linear in the hemoglobin species,
    // dh/dt = A h, provided no reaction has two hemoglobin reactants; then
    // its equilibrium is the null vector of A
    forAll(k_, r)
    {
        if (reactantB_[r] >= 0 && reactantA_[r] != o2Index_ && reactantB_[r] != o2Index_)
        {
            FatalErrorInFunction
                << "reaction " << r << " (" << equation(r).c_str() << ") has "
                << "two hemoglobin reactants: the equilibrium at fixed O2 is "
                << "then not a linear problem" << exit(FatalError);
        }
    }
    labelList hb;
    forAll(species_, s)
    {
        if (s != o2Index_)
        {
            hb.append(s);
        }
    }
    const label m = hb.size();

    // The hemoglobin block of the Jacobian is A whatever the hemoglobin
    // concentrations are, the network being linear in them
    scalarField dfdt(n);
    scalarSquareMatrix J(n, Zero);
    jacobian(0, c, dfdt, J);

    scalarSquareMatrix A(m, Zero);
    scalarField rhs(m, Zero);
    for (label i = 0; i < m; ++i)
    {
        for (label j = 0; j < m; ++j)
        {
            A(i, j) = J(hb[i], hb[j]);
        }
    }
    // One balance is redundant (tetramers are conserved): replace it by the
    // tetramer total
    for (label j = 0; j < m; ++j)
    {
        A(0, j) = 1;
    }
    rhs[0] = tetramer;
    LUsolve(A, rhs);

    forAll(hb, i)
    {
        c[hb[i]] = rhs[i];
    }
    return tc;
}


void Foam::hemoglobinKinetics::derivatives
(
    const scalar t,
    const scalarField& c,
    scalarField& dcdt
) const
{
    ++nDerivatives_;
    dcdt = Zero;
    forAll(k_, r)
    {
        const scalar w = rate(r, c);
        for (label q = changeStart_[r]; q < changeStart_[r + 1]; ++q)
        {
            dcdt[changeSpecies_[q]] += changeCoeff_[q]*w;
        }
    }
    if (fixedO2_)
    {
        dcdt[o2Index_] = 0;
    }
}


void Foam::hemoglobinKinetics::jacobian
(
    const scalar t,
    const scalarField& c,
    scalarField& dfdt,
    scalarSquareMatrix& dfdc
) const
{
    ++nJacobians_;
    dfdt = Zero;
    dfdc = Zero;
    forAll(k_, r)
    {
        // rate = k c_a c_b: d/dc_a = k c_b and d/dc_b = k c_a; for a = b the
        // two contributions add up to 2 k c_a, the second-order derivative
        const label a = reactantA_[r];
        const label b = reactantB_[r];
        const scalar dwda = (b < 0 ? k_[r] : k_[r]*c[b]);
        for (label q = changeStart_[r]; q < changeStart_[r + 1]; ++q)
        {
            const label s = changeSpecies_[q];
            dfdc(s, a) += changeCoeff_[q]*dwda;
            if (b >= 0)
            {
                dfdc(s, b) += changeCoeff_[q]*k_[r]*c[a];
            }
        }
    }
    if (fixedO2_)
    {
        for (label j = 0; j < dfdc.n(); ++j)
        {
            dfdc(o2Index_, j) = 0;
        }
    }
}


bool Foam::hemoglobinKinetics::stationary(const scalarField& c) const
{
    // Net rate of each species and the sum of the magnitudes of the terms
    // it is made of: the rounding error of the net rate is a few eps times
    // that sum, so a net rate below stationaryRoundoff_ eps times it is
    // indistinguishable from zero
    net_ = Zero;
    gross_ = Zero;
    forAll(k_, r)
    {
        const scalar w = rate(r, c);
        for (label q = changeStart_[r]; q < changeStart_[r + 1]; ++q)
        {
            const label s = changeSpecies_[q];
            net_[s] += changeCoeff_[q]*w;
            gross_[s] += mag(changeCoeff_[q]*w);
        }
    }
    const scalar eps = std::numeric_limits<scalar>::epsilon();
    forAll(net_, s)
    {
        if (fixedO2_ && s == o2Index_)
        {
            continue;
        }
        if (mag(net_[s]) > stationaryRoundoff_*eps*gross_[s])
        {
            return false;
        }
    }
    return true;
}


void Foam::hemoglobinKinetics::solve
(
    scalarField& c,
    const scalar dt,
    const ODESolver& solver,
    scalar& dtTry
) const
{
    if (dt <= 0)
    {
        return;
    }
    // A cell in equilibrium to round-off is left as it is.  Not only to save
    // the work: there every extrapolation stage of seulex returns the same
    // bits, its error estimate is exactly 0, and its order test
    // (err >= errOld, both 0) rejects every step down to underflow.
    if (stationary(c))
    {
        ++nStationary_;
        return;
    }
    // No estimate yet: try the whole interval and let the error control cut
    // it.  A longer estimate is kept as it is: ODESolver::solve truncates
    // the last sub-step to land on dt and hands the untruncated estimate
    // back, so a slowly changing cell keeps taking one step per call.
    if (!(dtTry > 0))
    {
        dtTry = dt;
    }
    solver.solve(0, dt, c, dtTry);
}


// ************************************************************************* //
