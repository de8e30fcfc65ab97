// Controls of the outer (elastic + pressure-velocity) iterations and of the
// adaptive time step, from system/fvSolution RBC {} and system/controlDict
const dictionary& rbcDict = mesh.solutionDict().subDict("RBC");
const label nOuterMax = rbcDict.getOrDefault<label>("nOuterCorrectors", 200);
const label nOuterMin = rbcDict.getOrDefault<label>("minOuterCorrectors", 2);
const scalar outerTolerance = rbcDict.getOrDefault<scalar>("outerTolerance", 1e-6);
// normalised initial residuals of the momentum and pressure equations at the
// start of an outer iteration (the Stokes solve at the current stress)
const scalar residualTolerance = rbcDict.getOrDefault<scalar>("residualTolerance", 1e-6);
const scalar velocityScale = rbcDict.get<scalar>("velocityScale");
const label nNonOrthCorr = rbcDict.getOrDefault<label>("nNonOrthogonalCorrectors", 1);
const scalar maxNonOrth = rbcDict.getOrDefault<scalar>("maxNonOrthogonality", 70);
const scalar maxSkew = rbcDict.getOrDefault<scalar>("maxSkewness", 4);
const scalar pressureRelax = rbcDict.getOrDefault<scalar>("pressureRelaxation", 0.3);
const label nInner = rbcDict.getOrDefault<label>("nInnerCorrectors", 5);
const label nPressureCorr = rbcDict.getOrDefault<label>("nCorrectors", 1);
// eta = factor x 2 W1 x dt: a factor above 1 over-damps the fixed-point
// iteration on the positions (stabler, more iterations); it does not change
// the converged solution
const scalar elasticViscosityFactor = rbcDict.getOrDefault<scalar>("elasticViscosityFactor", 1.0);
const bool conserveVolume = rbcDict.getOrDefault<bool>("conserveVolume", true);
// keep every membrane cell's volume (membraneCellVolumes says why)
const bool conserveMembraneCells = rbcDict.getOrDefault<bool>("conserveMembraneCells", true);
// fraction of the membrane cells' hourglass mismatch removed per step
// (membraneHourglass says why; 0 switches it off)
const scalar hourglassDamping = rbcDict.getOrDefault<scalar>("hourglassDamping", 0.5);
const bool consistent = rbcDict.getOrDefault<bool>("consistent", false);

const bool adaptive = runTime.controlDict().getOrDefault<bool>("adjustTimeStep", true);
const scalar maxDeltaT = runTime.controlDict().getOrDefault<scalar>("maxDeltaT", GREAT);
const scalar minDeltaT = runTime.controlDict().getOrDefault<scalar>("minDeltaT", 1e-9);
const label growBelow = runTime.controlDict().getOrDefault<label>("growBelowIterations", 60);
