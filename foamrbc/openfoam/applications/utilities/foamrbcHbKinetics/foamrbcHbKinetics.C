/*---------------------------------------------------------------------------*\
    foamrbcHbKinetics — part of foamrbc

Description
    Runs one 0D hemoglobin–O2 transient with the hemoglobinKinetics ODE
    system and an OpenFOAM ODE solver, the way rbcFoam is to advance one
    cytosol cell: one hemoglobinKinetics::solve call per output interval,
    carrying the cell's sub-step estimate from call to call.

    Reads
        constant/hemoglobinKinetics   coefficients (foamrbc.chemistry.foam_export)
        system/kineticsRunDict        the run:

            mode        fixedPO2;     // or closedVolume
            initialState
            {
                PO2         [1 -1 -2 0 0 0 0] 13332.2;  // dissolved O2 at t = 0 [Pa]
                hemoglobin  explicit;  // or equilibrium
                // explicit: every hemoglobin species [mol/m^3]
                concentrations { H0_T [0 -3 0 0 1 0 0] 1.2e-3; ... }
                // equilibrium: this much hemoglobin at equilibrium with this PO2
                equilibriumPO2 [1 -1 -2 0 0 0 0] 5332.9;
                tetramerConcentration [0 -3 0 0 1 0 0] 5.2;
            }
            outputTimes (0 1e-7 ...);  // [s], ascending, from t = 0
            ODESolver { solver seulex; relTol 1e-8; absTol 1e-12; maxSteps 100000; }
            initialStep 1e-9;          // [s], optional (default: first interval)
            repeat      1;             // optional: integrate N times, for timing
            output      "kinetics.csv";
            writeRates  false;         // optional: also write f and J at t = 0 to rates.csv

    Writes the CSV <case>/<output>: '#' lines with the run's settings and
    work figures (wall time of the integration alone, right-hand side and
    Jacobian evaluations, solve calls), then t, SO2, PO2 and every species.

Usage
    foamrbcHbKinetics [-case DIR]
\*---------------------------------------------------------------------------*/

#include "argList.H"
#include "Time.H"
#include "IOdictionary.H"
#include "OFstream.H"
#include "ODESolver.H"
#include "dimensionedScalar.H"
#include "Switch.H"
#include "hemoglobinKinetics.H"

#include <chrono>

using namespace Foam;

namespace
{

//- The hemoglobin part of the initial state [mol/m^3]
scalarField initialHemoglobin
(
    const hemoglobinKinetics& kinetics,
    const dictionary& initDict
)
{
    const word how(initDict.get<word>("hemoglobin"));
    const label n = kinetics.nEqns();

    if (how == "equilibrium")
    {
        const scalar p =
            dimensionedScalar("equilibriumPO2", dimPressure, initDict).value();
        if (!(p >= 0))
        {
            FatalIOErrorInFunction(initDict)
                << "equilibriumPO2 must be >= 0 Pa, got " << p
                << exit(FatalIOError);
        }
        const scalar tetramer = dimensionedScalar
        (
            "tetramerConcentration", dimMoles/dimVolume, initDict
        ).value();
        if (!(tetramer > 0))
        {
            FatalIOErrorInFunction(initDict)
                << "tetramerConcentration must be positive, got " << tetramer
                << exit(FatalIOError);
        }
        return scalarField(kinetics.equilibrium(p, tetramer));
    }

    if (how != "explicit")
    {
        FatalIOErrorInFunction(initDict)
            << "hemoglobin '" << how << "': allowed are explicit "
            << "(concentrations {...}) or equilibrium (equilibriumPO2)"
            << exit(FatalIOError);
    }

    const dictionary& cDict = initDict.subDict("concentrations");
    const wordList& species = kinetics.species();
    forAllConstIters(cDict, iter)
    {
        const label s = species.find(iter().keyword());
        if (s < 0 || s == kinetics.o2Index())
        {
            FatalIOErrorInFunction(cDict)
                << "'" << iter().keyword() << "' is not a hemoglobin "
                << "species of the mechanism (dissolved O2 is set by PO2)"
                << exit(FatalIOError);
        }
    }
    scalarField c(n, Zero);
    forAll(species, s)
    {
        if (s == kinetics.o2Index())
        {
            continue;
        }
        c[s] = dimensionedScalar(species[s], dimMoles/dimVolume, cDict).value();
        if (!(c[s] >= 0))
        {
            FatalIOErrorInFunction(cDict)
                << "concentration of " << species[s] << " must be >= 0, got "
                << c[s] << exit(FatalIOError);
        }
    }
    return c;
}


//- Output times: ascending and not before the step at t = 0
scalarList readOutputTimes(const dictionary& runDict)
{
    const scalarList times(runDict.get<scalarList>("outputTimes"));
    if (times.empty())
    {
        FatalIOErrorInFunction(runDict)
            << "outputTimes is empty" << exit(FatalIOError);
    }
    forAll(times, i)
    {
        if (!(times[i] >= (i ? times[i - 1] : 0)))
        {
            FatalIOErrorInFunction(runDict)
                << "outputTimes must be >= 0 and ascending; entry " << i
                << " is " << times[i] << exit(FatalIOError);
        }
    }
    return times;
}

} // End anonymous namespace


int main(int argc, char *argv[])
{
    argList::addNote
    (
        "Run one 0D hemoglobin-O2 transient (constant/hemoglobinKinetics,"
        " system/kineticsRunDict) with an OpenFOAM ODE solver; write a CSV"
    );
    argList::noParallel();

    #include "setRootCase.H"
    #include "createTime.H"

    IOdictionary kineticsDict
    (
        IOobject
        (
            "hemoglobinKinetics",
            runTime.constant(),
            runTime,
            IOobject::MUST_READ,
            IOobject::NO_WRITE,
            false
        )
    );
    IOdictionary runDict
    (
        IOobject
        (
            "kineticsRunDict",
            runTime.system(),
            runTime,
            IOobject::MUST_READ,
            IOobject::NO_WRITE,
            false
        )
    );

    const word mode(runDict.get<word>("mode"));
    if (mode != "fixedPO2" && mode != "closedVolume")
    {
        FatalIOErrorInFunction(runDict)
            << "mode '" << mode << "': allowed are fixedPO2 (dissolved O2 "
            << "held, an infinite reservoir) or closedVolume (O2 consumed "
            << "by binding)" << exit(FatalIOError);
    }

    hemoglobinKinetics kinetics(kineticsDict, mode == "fixedPO2");
    const label o2 = kinetics.o2Index();

    const dictionary& initDict = runDict.subDict("initialState");
    const scalar p0 = dimensionedScalar("PO2", dimPressure, initDict).value();
    if (!(p0 >= 0))
    {
        FatalIOErrorInFunction(initDict)
            << "PO2 must be >= 0 Pa, got " << p0 << exit(FatalIOError);
    }
    scalarField c0(initialHemoglobin(kinetics, initDict));
    c0[o2] = kinetics.o2Concentration(p0);

    if (runDict.lookupOrDefault<Switch>("writeRates", false))
    {
        // The right-hand side and the analytic Jacobian at the initial
        // state, for checking them against an independent implementation
        const label n = kinetics.nEqns();
        scalarField f(n);
        scalarField dfdt(n);
        scalarSquareMatrix J(n, Zero);
        kinetics.derivatives(0, c0, f);
        kinetics.jacobian(0, c0, dfdt, J);
        OFstream rates(runTime.path()/"rates.csv");
        rates.precision(17);
        rates << "# row 0: dc/dt [mol/(m3 s)]; rows 1..n: d(dc_i/dt)/dc_j" << nl;
        forAll(f, j)
        {
            rates << (j ? "," : "") << f[j];
        }
        rates << nl;
        for (label i = 0; i < n; ++i)
        {
            for (label j = 0; j < n; ++j)
            {
                rates << (j ? "," : "") << J(i, j);
            }
            rates << nl;
        }
    }

    const scalarList times(readOutputTimes(runDict));
    const dictionary& odeDict = runDict.subDict("ODESolver");
    {
        // ODESolver::New reports an unknown name with an empty message in
        // v1912 (an IO error raised through FatalError), so check it here
        const word solverName(odeDict.get<word>("solver"));
        if (!ODESolver::dictionaryConstructorTablePtr_->found(solverName))
        {
            FatalIOErrorInFunction(odeDict)
                << "unknown ODE solver " << solverName << "; valid solvers: "
                << ODESolver::dictionaryConstructorTablePtr_->sortedToc()
                << exit(FatalIOError);
        }
    }
    autoPtr<ODESolver> solverPtr(ODESolver::New(kinetics, odeDict));
    const ODESolver& solver = solverPtr();

    const scalar initialStep = runDict.lookupOrDefault<scalar>("initialStep", 0);
    const label repeat = runDict.lookupOrDefault<label>("repeat", 1);
    if (repeat < 1 || initialStep < 0)
    {
        FatalIOErrorInFunction(runDict)
            << "need repeat >= 1 and initialStep >= 0 (0: first interval), "
            << "got " << repeat << " and " << initialStep
            << exit(FatalIOError);
    }

    List<scalarField> states(times.size());
    label nSolveCalls = 0;
    kinetics.resetCounters();

    // Only the integration is timed: start-up and dictionary reading are
    // paid once by rbcFoam, the solve calls once per cell and time step
    const std::chrono::steady_clock::time_point start =
        std::chrono::steady_clock::now();
    for (label rep = 0; rep < repeat; ++rep)
    {
        scalarField c(c0);
        scalar t = 0;
        scalar dtTry = initialStep;
        forAll(times, i)
        {
            const scalar dt = times[i] - t;
            if (dt > 0)
            {
                kinetics.solve(c, dt, solver, dtTry);
                ++nSolveCalls;
            }
            t = times[i];
            if (rep == 0)
            {
                states[i] = c;
            }
        }
    }
    const scalar wallTime =
        std::chrono::duration<double>
        (
            std::chrono::steady_clock::now() - start
        ).count();

    const fileName output
    (
        runTime.path()/runDict.lookupOrDefault<fileName>("output", "kinetics.csv")
    );
    OFstream os(output);
    os.precision(17);
    os  << "# foamrbcHbKinetics" << nl
        << "# mode " << mode << nl
        << "# solver " << odeDict.get<word>("solver") << nl
        << "# relTol " << odeDict.lookupOrDefault<scalar>("relTol", 1e-4) << nl
        << "# absTol " << odeDict.lookupOrDefault<scalar>("absTol", SMALL) << nl
        << "# repeat " << repeat << nl
        << "# integrationWallTime " << wallTime << nl
        << "# nSolveCalls " << nSolveCalls << nl
        << "# nDerivatives " << kinetics.nDerivatives() << nl
        << "# nJacobians " << kinetics.nJacobians() << nl
        << "# nStationary " << kinetics.nStationary() << nl;

    os  << "t[s],SO2[1],PO2[Pa]";
    forAll(kinetics.species(), s)
    {
        os  << ',' << kinetics.species()[s] << "[mol/m3]";
    }
    os  << nl;
    forAll(times, i)
    {
        const scalarField& c = states[i];
        os  << times[i] << ',' << kinetics.saturation(c) << ','
            << kinetics.pO2(c);
        forAll(c, s)
        {
            os  << ',' << c[s];
        }
        os  << nl;
    }

    Info<< "Hemoglobin transient (" << mode << ", "
        << odeDict.get<word>("solver") << "): SO2 "
        << kinetics.saturation(states.first()) << " -> "
        << kinetics.saturation(states.last()) << " in " << times.last()
        << " s; " << nSolveCalls/repeat << " solve calls, "
        << kinetics.nDerivatives()/repeat << " derivatives, "
        << kinetics.nJacobians()/repeat << " Jacobians per run; "
        << wallTime/repeat << " s wall per run" << nl
        << "Wrote " << output << nl << nl
        << "End" << nl << endl;

    return 0;
}


// ************************************************************************* //
