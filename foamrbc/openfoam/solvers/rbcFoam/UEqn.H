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

UEqn.relax();

solve(UEqn == reconstructFlux(phiForce - fvc::snGrad(p)*mesh.magSf()));
