// A step of the frozen flow (freezeSteadyFlow, readControls.H): the window,
// the cells and the converged lab-frame flow translate with the camera
// velocity of the last full step. A translation changes neither the
// deformation gradients, the stress nor the mesh quality, and the face
// fluxes travel with their faces; the species are solved on the translated
// mesh, convected relative to it as in a full step
{
    const scalar dt = runTime.deltaTValue();
    pointField translated(mesh.points());
    translated.replace(vector::X, translated.component(vector::X) + frozenVelocity*dt);
    mesh.movePoints(translated);

    #include "speciesEqn.H"
    ++frozenSteps;

    info.deltaT = dt;
    info.outerIterations = 0;
    info.velocityChange = 0;
    info.membraneVolumeError = 0;
    info.membraneHourglass = 0;
    info.membraneFluxMismatch = 0;
    info.volumeCorrection = scalarList(solid.nRedCells(), Zero);
    info.wallTime = runTime.elapsedClockTime();
    info.flowFrozen = true;
    camera->record(info, points0, dt);
    measures.write(U, p, phi, info);
    Info<< "    frozen flow step " << frozenSteps << " of " << freezeRefreshSteps
        << ": translated " << frozenVelocity*dt << " m" << nl << endl;

    if (camera->reachedEnd(mesh.points()))
    {
        return finishAtCapillaryEnd(runTime, *camera);
    }
    runTime.write();
    if (adaptive)
    {
        runTime.setDeltaT(min(1.25*dt, maxDeltaT));
    }
    landOnEndTime(runTime);
}
