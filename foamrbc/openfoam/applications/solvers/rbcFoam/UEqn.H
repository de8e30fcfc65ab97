// Quasi-steady Stokes momentum over all zones:
//   -div((mu + eta) grad U) - div(mu dev2(grad U^T)) = -grad p + div(tau) - div(eta grad U*)
// The implicit elastic viscosity eta = 2 W1 dt (membrane cells) linearises
// tau(x^n + dt u) about the iterate U* it was evaluated at; the eta terms cancel at
// convergence, so the converged step is backward Euler in the positions.

volScalarField eta("eta", elasticViscosityFactor*secantModulus*runTime.deltaT());
volScalarField muEff("muEff", mu + eta);

tmp<fvVectorMatrix> tUEqn
(
  - fvm::laplacian(muEff, U)
  - fvc::div(mu*dev2(T(fvc::grad(U))))
  + fvc::laplacian(eta, Ustar)
);
fvVectorMatrix& UEqn = tUEqn.ref();

// The relaxation source (1 - alpha)/alpha A U uses U as it is now; pEqn.H
// needs it and the face flux of the same iterate (see there)
const volVectorField Urelaxed("Urelaxed", U);
const surfaceScalarField phiRelaxed("phiRelaxed", phi);
const scalar alphaU = mesh.relaxEquation("U") ? mesh.equationRelaxationFactor("U") : 1.0;
UEqn.relax(alphaU);

{
    // The axial and radial components: on the wedge the out-of-plane Uz is
    // ~0 and its normalised residual is round-off over round-off
    const vector residual
    (
        solve(UEqn == reconstructFlux(phiForce - fvc::snGrad(p)*mesh.magSf())).initialResidual()
    );
    if (inner == 0) info.momentumResidual = max(residual.x(), residual.y());
}
