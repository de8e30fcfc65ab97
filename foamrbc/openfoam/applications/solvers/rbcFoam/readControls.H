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
const scalar elasticViscosityFactor0 = rbcDict.getOrDefault<scalar>("elasticViscosityFactor", 1.0);
// A step that does not converge is first retried at the same deltaT with the
// factor doubled, up to this (the default: never), and only then with half the
// step; the factor halves back after relaxElasticViscosityAfter converged steps,
// a wait that doubles (up to 8x) each time a step fails right after it.
// Where the iteration, not the time discretisation, limits the step (the seed's
// 3 um throat) that keeps deltaT ~3x larger; where the step is easy a factor
// above 1 costs iterations (straight 9 um part: 75 outer per step against 42)
const scalar maxElasticViscosityFactor =
    max(elasticViscosityFactor0, rbcDict.getOrDefault<scalar>("maxElasticViscosityFactor", elasticViscosityFactor0));
const label relaxElasticViscosityAfter = rbcDict.getOrDefault<label>("relaxElasticViscosityAfter", 10);
scalar elasticViscosityFactor = elasticViscosityFactor0;
label stepsSinceFactorChange = 0;
label factorRelaxWait = relaxElasticViscosityAfter;
bool factorJustRelaxed = false;
// Anderson acceleration of the outer iterations: the number of earlier
// iterates combined (0: plain fixed-point iteration). Measured in the seed's
// 3 um throat and on the straight part: see andersonAcceleration.H and
// docs/rbcFoam.md
andersonAcceleration acceleration(rbcDict.getOrDefault<label>("andersonDepth", 0));
if (acceleration.active() && residualTolerance > 1e-4)
{
    // judged by the velocity change alone, the accelerated iteration can stop
    // with a mode nothing restores (a rigid translation) off by the tolerance
    WarningInFunction
        << "andersonDepth > 0 with residualTolerance " << residualTolerance
        << ": the outer iterations are judged by the velocity change alone;"
        << " keep residualTolerance <= 1e-4 with the acceleration, or set"
        << " andersonDepth 0" << endl;
}
const bool conserveVolume = rbcDict.getOrDefault<bool>("conserveVolume", true);
// keep every membrane cell's volume (membraneCellVolumes says why)
const bool conserveMembraneCells = rbcDict.getOrDefault<bool>("conserveMembraneCells", true);
// move the membrane points so that the outer surface sweeps its fluxes, in
// smooth modes, and the red cell keeps its volume (membraneFluxMotion says why)
const bool membraneFollowsFlux = rbcDict.getOrDefault<bool>("membraneFollowsFlux", true);
// smooth modes of the outer surface that follow its fluxes (cos(k pi s),
// k < membraneFluxModes). 1: the red cell's volume only; 4 also bent the
// shape by the membrane's spurious face fluxes where it expands after a
// constriction (capillary-1, skewness 1.5 -> 4, L/D -7 %)
const label membraneFluxModes = rbcDict.getOrDefault<label>("membraneFluxModes", 1);
// fraction of the membrane cells' hourglass mismatch removed per step
// (membraneHourglass says why; 0 switches it off)
const scalar hourglassDamping = rbcDict.getOrDefault<scalar>("hourglassDamping", 0.5);
const bool consistent = rbcDict.getOrDefault<bool>("consistent", false);

const bool adaptive = runTime.controlDict().getOrDefault<bool>("adjustTimeStep", true);
const scalar maxDeltaT = runTime.controlDict().getOrDefault<scalar>("maxDeltaT", GREAT);
const scalar minDeltaT = runTime.controlDict().getOrDefault<scalar>("minDeltaT", 1e-9);
const label growBelow = runTime.controlDict().getOrDefault<label>("growBelowIterations", 60);
// a step that takes the mesh across the quality limits with a jump (a rise of
// more than these in one step; the first step of a run always counts) is
// retried once with half the step, which is then held for
// relaxElasticViscosityAfter steps. Measured jumps: 63 -> 72 deg in the 3 um
// throat, 53 -> 178 deg at the five cells' start-up; wear at the limit in
// oxygen-6.5's throat 0.7-4 deg per step
const scalar foldJumpNonOrth = rbcDict.getOrDefault<scalar>("foldJumpNonOrthogonality", 5);
const scalar foldJumpSkewness = rbcDict.getOrDefault<scalar>("foldJumpSkewness", 0.5);
bool qualityRetried = false;
label holdDeltaT = 0;
scalar lastMaxNonOrth = -GREAT;
scalar lastMaxSkew = -GREAT;
// Frozen flow (camera frame with species): where the wall is uniform over the
// window and the membrane moves rigidly, the converged Stokes flow is steady
// in the camera frame, and only the species change. A frozen step translates
// the mesh and the flow with the camera velocity of the last full step and
// solves the species alone. It is entered after a full step whose membrane
// points' steps were within freezeRigidTolerance of a rigid translation (root
// mean square, relative to the translation) with the wall uniform over the
// window and the next two steps' travel within freezeWallTolerance
// (relative radius change); it is left before the window would reach a change
// of the wall, and after freezeRefreshSteps frozen steps a full step re-checks
// the flow. Measured error and speed-up: docs/rbcFoam.md
const bool freezeSteadyFlow = rbcDict.getOrDefault<bool>("freezeSteadyFlow", false);
const scalar freezeRigidTolerance = rbcDict.getOrDefault<scalar>("freezeRigidTolerance", 0.02);
const scalar freezeWallTolerance = rbcDict.getOrDefault<scalar>("freezeWallTolerance", 1e-3);
const label freezeRefreshSteps = rbcDict.getOrDefault<label>("freezeRefreshSteps", 20);
bool flowFrozen = false;
label frozenSteps = 0;
scalar frozenVelocity = 0;
