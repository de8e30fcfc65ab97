// SIMPLE(C) pressure correction with the elastic force in the face flux.
// Pressure and elastic force both enter the cell velocity through
// fvc::reconstruct of face quantities: if snGrad(p)|Sf| equals the face force
// on every face, the velocity is exactly zero (balanced forces).
{
    volScalarField rAU(1.0/UEqn.A());
    // SIMPLEC's 1/(A - H1) is ill-conditioned for pure Stokes (A ~ H1 in the
    // interior of a diffusion matrix), so it is optional
    volScalarField rAtU(consistent ? volScalarField(1.0/(1.0/rAU - UEqn.H1())) : rAU);
    surfaceScalarField rAtUf("rAtUf", fvc::interpolate(rAtU));

    // SIMPLEC: the net face force (elastic minus pressure gradient) of the
    // previous iterate moves from rAU to rAtU in both HbyA and its flux, so
    // that at convergence U = rAU (H + f - grad p) and phi is its Rhie-Chow
    // flux with rAU: the fixed point is the momentum solution whatever rAtU.
    // (Correcting only the pressure part, as simpleFoam does, leaves the
    // elastic force weighted by rAtU at the fixed point: a spurious flow.)
    volVectorField HbyA(constrainHbyA(rAU*UEqn.H(), U, p));
    surfaceScalarField phiHbyA("phiHbyA", fvc::flux(HbyA) + rAtUf*phiForce);
    // HbyA holds (1 - alpha) U of the relaxation: take its flux as the face
    // flux phi of that iterate, not the interpolated cell velocity, so the
    // converged Rhie-Chow flux (and the solution) does not depend on alpha
    phiHbyA += (1 - alphaU)*(phiRelaxed - fvc::flux(Urelaxed));
    if (consistent)
    {
        const surfaceScalarField netForce(phiForce - fvc::snGrad(p)*mesh.magSf());
        phiHbyA += fvc::interpolate(rAU - rAtU)*netForce;
        HbyA += (rAU - rAtU)*reconstructFlux(netForce);
    }

    tmp<volScalarField> trAtU(rAtU);
    constrainPressure(p, U, phiHbyA, trAtU());

    for (label corr = 0; corr <= nNonOrthCorr; ++corr)
    {
        fvScalarMatrix pEqn(fvm::laplacian(rAtUf, p) == fvc::div(phiHbyA));
        pEqn.setReference(pRefCell, pRefValue);
        const scalar residual = pEqn.solve().initialResidual();
        if (inner == 0 && pCorr == 0 && corr == 0) info.pressureResidual = residual;
        if (corr == nNonOrthCorr)
        {
            phi = phiHbyA - pEqn.flux();
        }
    }

    p.relax(pressureRelax);

    U = HbyA + rAtU*reconstructFlux(phiForce - fvc::snGrad(p)*mesh.magSf());
    U.correctBoundaryConditions();
}
