// Controls of the outer (elastic + pressure-velocity) iterations and of the
// adaptive time step, from system/fvSolution RBC {} and system/controlDict
const dictionary& rbcDict = mesh.solutionDict().subDict("RBC");
const label nOuterMax = rbcDict.getOrDefault<label>("nOuterCorrectors", 200);
const label nOuterMin = rbcDict.getOrDefault<label>("minOuterCorrectors", 2);
const scalar outerTolerance = rbcDict.getOrDefault<scalar>("outerTolerance", 1e-6);
const scalar velocityScale = rbcDict.get<scalar>("velocityScale");
const label nNonOrthCorr = rbcDict.getOrDefault<label>("nNonOrthogonalCorrectors", 1);
const scalar maxNonOrth = rbcDict.getOrDefault<scalar>("maxNonOrthogonality", 70);
const scalar maxSkew = rbcDict.getOrDefault<scalar>("maxSkewness", 4);
const scalar pressureRelax = rbcDict.getOrDefault<scalar>("pressureRelaxation", 0.3);
const label nInner = rbcDict.getOrDefault<label>("nInnerCorrectors", 1);
const label nPressureCorr = rbcDict.getOrDefault<label>("nCorrectors", 1);
// eta = factor x 2 W1 x dt: a factor above 1 over-damps the fixed-point
// iteration on the positions (stabler, more iterations); it does not change
// the converged solution
const scalar elasticViscosityFactor = rbcDict.getOrDefault<scalar>("elasticViscosityFactor", 1.0);
const bool conserveVolume = rbcDict.getOrDefault<bool>("conserveVolume", true);
const bool consistent = rbcDict.getOrDefault<bool>("consistent", false);

const bool adaptive = runTime.controlDict().getOrDefault<bool>("adjustTimeStep", true);
const scalar maxDeltaT = runTime.controlDict().getOrDefault<scalar>("maxDeltaT", GREAT);
const scalar minDeltaT = runTime.controlDict().getOrDefault<scalar>("minDeltaT", 1e-9);
const label growBelow = runTime.controlDict().getOrDefault<label>("growBelowIterations", 10);

// SIMPLEC: 1/(A/alpha - H1) ~ rAU/(1 - alpha) for Stokes. With alpha near 1 the
// Rhie-Chow coefficient grows so large that the elastic outer iteration
// diverges (pressure checkerboard + tangential slip at the membrane's outer
// surface); alpha ~ 0.7 is stable
if (consistent && mesh.relaxEquation("U") && mesh.equationRelaxationFactor("U") > 0.8)
{
    WarningInFunction
        << "RBC.consistent yes with U relaxation " << mesh.equationRelaxationFactor("U")
        << " > 0.8: the elastic outer iterations diverge for stiff membranes; use about 0.7"
        << endl;
}
