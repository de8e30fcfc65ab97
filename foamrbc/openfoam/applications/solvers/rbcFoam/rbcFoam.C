/*---------------------------------------------------------------------------*\
    rbcFoam — part of foamrbc

Description
    Deformable red blood cells in Stokes plasma flow, 2D-axisymmetric (wedge),
    on a body-fitted mesh whose membrane cells move with the material
    (the seed paper's standard ALE; the camera frame slots into the mesh
    motion).

    One momentum equation over plasma, membrane and cytosol,
        div(mu (grad u + grad u^T)) - grad p + div(tau_el) = 0,  div u = 0,
    tau_el = 2 W1(I1bar) dev(Bbar) in membrane cells from the reference
    positions of their points (membraneSolid). Each step is backward Euler in
    the membrane positions, x^{n+1} = x^n + dt u^{n+1}, solved by outer
    iterations that re-evaluate tau_el at the provisional positions, with an
    implicit elastic viscosity and SIMPLEC pressure-velocity coupling; the
    outer iterations are Anderson-accelerated (andersonAcceleration).

    Steps that fail to converge are retried with a larger elastic viscosity,
    then with half the step; a step that folds the mesh is retried once with
    half the step; steps that converge quickly grow it. The run stops cleanly, after writing, when the
    mesh quality crosses the thresholds (the run loop then remeshes) or when
    the solution diverges; postProcessing/rbcFoam/status says why.
\*---------------------------------------------------------------------------*/

#include "fvCFD.H"
#include "membraneSolid.H"
#include "membraneMeshMotion.H"
#include "membraneCellVolumes.H"
#include "membraneHourglass.H"
#include "membraneFluxMotion.H"
#include "cameraMeshMotion.H"
#include "redCellMeasures.H"
#include "redCellSpecies.H"
#include "reconstructFlux.H"
#include "elasticForceFlux.H"
#include "andersonAcceleration.H"
#include "polyMeshTools.H"
#include "volPointInterpolation.H"
#include "unitConversion.H"
#include "OFstream.H"
#include "scalarIOList.H"

using namespace Foam;

namespace
{

//- Write the run's end state for the Python run loop
void writeStatus(const Time& runTime, const word& state, const string& reason)
{
    const fileName dir(runTime.globalPath()/"postProcessing"/"rbcFoam");
    mkDir(dir);
    OFstream os(dir/"status");
    os  << "state " << state << ";\ntime " << runTime.value()
        << ";\nreason \"" << reason.c_str() << "\";\n";
    Info<< "rbcFoam: " << state << " at t = " << runTime.value() << ": "
        << reason.c_str() << endl;
}

//- False for NaN/inf, or a velocity so far above the flow's scale that the
//  iteration is running away (evaluating the stress of such a state would
//  overflow and trap)
bool finiteField(const volVectorField& U, const volScalarField& p, scalar velocityScale)
{
    for (const vector& u : U.primitiveField())
    {
        if (!std::isfinite(u.x()) || !std::isfinite(u.y()) || !std::isfinite(u.z())) return false;
        if (mag(u) > 1e4*velocityScale) return false;
    }
    for (const scalar v : p.primitiveField())
    {
        if (!std::isfinite(v)) return false;
    }
    return true;
}

//- The outer iteration's state as one vector, for its Anderson acceleration:
//  cell velocities, cell pressures, face fluxes (internal and boundary)
scalarField packState
(
    const volVectorField& U, const volScalarField& p, const surfaceScalarField& phi
)
{
    label n = 3*U.size() + p.size() + phi.size();
    for (const auto& pf : phi.boundaryField()) n += pf.size();
    scalarField state(n);
    label i = 0;
    for (const vector& u : U.primitiveField())
    {
        state[i++] = u.x(); state[i++] = u.y(); state[i++] = u.z();
    }
    for (const scalar v : p.primitiveField()) state[i++] = v;
    for (const scalar v : phi.primitiveField()) state[i++] = v;
    for (const auto& pf : phi.boundaryField())
    {
        for (const scalar v : pf) state[i++] = v;
    }
    return state;
}

void unpackState
(
    const scalarField& state, volVectorField& U, volScalarField& p, surfaceScalarField& phi
)
{
    label i = 0;
    for (vector& u : U.primitiveFieldRef())
    {
        u.x() = state[i++]; u.y() = state[i++]; u.z() = state[i++];
    }
    for (scalar& v : p.primitiveFieldRef()) v = state[i++];
    for (scalar& v : phi.primitiveFieldRef()) v = state[i++];
    for (auto& pf : phi.boundaryFieldRef())
    {
        for (scalar& v : pf) v = state[i++];
    }
    U.correctBoundaryConditions();
    p.correctBoundaryConditions();
}

//- The change of an outer iteration, the residual the acceleration fits: the
//  velocity relative to its scale and the pressure relative to its range.
//  Fitting the velocity alone let the combination cancel its change while the
//  pressure lagged: on the 30 % shell inflation, judged by the velocity change
//  alone, it ended 1.2 % from the exact radius against 0.4 % without it
scalarField outerResidual
(
    const volVectorField& U, const volVectorField& Uprev,
    const volScalarField& p, const volScalarField& pPrev,
    scalar velocityScale
)
{
    const scalar uScale = gMax(mag(U.primitiveField())()) + velocityScale;
    const scalar pScale =
        max(gMax(p.primitiveField()) - gMin(p.primitiveField()), SMALL);
    scalarField r(3*U.size() + p.size());
    label i = 0;
    forAll(U, celli)
    {
        const vector d((U[celli] - Uprev[celli])/uScale);
        r[i++] = d.x(); r[i++] = d.y(); r[i++] = d.z();
    }
    forAll(p, celli)
    {
        r[i++] = (p[celli] - pPrev[celli])/pScale;
    }
    return r;
}

//- Time::run ends the loop within half a step of the end time, before the
//  landing at the start of a step could act: a grown step would stop the run
//  short of it (the 5 um constriction ended at 14.93 of 15 ms)
void landOnEndTime(Time& runTime)
{
    const scalar remaining = runTime.endTime().value() - runTime.value();
    // (less than 1e-9 of the end time left is a landed step's round-off)
    if
    (
        remaining > 1e-9*runTime.endTime().value()
     && remaining < 1.5*runTime.deltaTValue()
    )
    {
        runTime.setDeltaT(remaining, false);
    }
}

//- Stop at the capillary's end: the camera window's outlet has reached it
int finishAtCapillaryEnd(Time& runTime, const cameraMeshMotion& camera)
{
    runTime.writeNow();
    writeStatus
    (
        runTime, "finished",
        "the camera window's outlet reached the capillary's end x = "
      + Foam::name(camera.capillaryEnd()) + " m"
    );
    Info<< "End\n" << endl;
    return 0;
}

} // End anonymous namespace


int main(int argc, char *argv[])
{
    argList::addNote
    (
        "Deformable red blood cells (Yeoh membrane, viscous cytosol) in Stokes"
        " plasma flow on a moving wedge mesh"
    );
    argList::noParallel();

    #include "setRootCase.H"
    #include "createTime.H"
    #include "createMesh.H"
    #include "readControls.H"
    #include "createFields.H"
    #include "createSpecies.H"

    stepInfo info;
    const bool debugOuter = rbcDict.getOrDefault<bool>("debugOuter", false);
    label outletPatch = mesh.boundaryMesh().findPatchID("outlet");

    Info<< "\nStarting time loop\n" << endl;

    while (runTime.run())
    {
        // State at the start of the step, to retry it with a smaller step
        const scalar t0 = runTime.value();
        const label index0 = runTime.timeIndex();
        const pointField points0(mesh.points());
        const volVectorField U0("U0", U);
        const volScalarField p0("p0", p);
        const surfaceScalarField phi0("phi0", phi);
        const volVectorField displacement0("displacement0", motion.smoothedDisplacement());

        // Land on the end time: a last step of up to 1.5 deltaT rather than
        // stopping short of it (Time::run stops within half a step)
        {
            const scalar remaining = runTime.endTime().value() - runTime.value();
            if (remaining < 1.5*runTime.deltaTValue())
            {
                runTime.setDeltaT(remaining, false);
            }
        }
        runTime++;
        Info<< "Time = " << runTime.timeName() << "  deltaT = "
            << runTime.deltaTValue() << endl;

        if (flowFrozen)
        {
            // leave the frozen flow before the window reaches a change of the
            // wall, and every freezeRefreshSteps steps for a full step
            const scalar shift = frozenVelocity*runTime.deltaTValue();
            const bool wallChanges =
                camera->wallRadiusVariation
                (
                    camera->inletPosition(points0) + shift,
                    camera->outletPosition(points0) + shift
                ) > freezeWallTolerance;
            if (wallChanges || frozenSteps >= freezeRefreshSteps)
            {
                Info<< "    flow unfrozen after " << frozenSteps << " steps: "
                    << (wallChanges ? "the wall changes ahead" : "a full step re-checks the flow")
                    << endl;
                flowFrozen = false;
                frozenSteps = 0;
            }
        }
        if (flowFrozen)
        {
            #include "frozenFlowStep.H"
            continue;
        }

        // Deformation at the start of the step, from the membrane points and
        // their reference positions; the outer iterations advance it by the
        // cell velocity gradient the momentum equation sees
        const tensorField Fn(F.primitiveField());

        bool converged = false;
        label outer = 0;
        label nInverted = 0;
        acceleration.reset();
        for (outer = 1; outer <= nOuterMax; ++outer)
        {
            p.storePrevIter();
            const volVectorField Uprev("Uprev", U);

            // Provisional stress after the step, from the cell velocity gradient
            // of the iterate U* (the implicit elastic viscosity is relative to it)
            const volVectorField Ustar("Ustar", U);
            {
                volSymmTensorField tauTrial("tauTrial", tau);
                volScalarField modulusTrial("modulusTrial", secantModulus);
                nInverted = solid.stress
                (
                    Fn, fvc::grad(U)(), runTime.deltaTValue(), tauTrial, modulusTrial
                );
                if (nInverted == 0)
                {
                    tau = tauTrial;
                    secantModulus = modulusTrial;
                }
                else if (debugOuter)
                {
                    Info<< "    outer " << outer << ": " << nInverted
                        << " membrane cells folded at the provisional positions" << endl;
                }
            }
            phiForce = forceFlux.flux(tau);

            // Pressure-velocity iterations at fixed elastic stress: the
            // pressure must have caught up with the elastic load before the
            // stress is re-evaluated, or the two chase each other
            for (label inner = 0; inner < nInner; ++inner)
            {
                #include "UEqn.H"
                // PISO-like: several pressure corrections per momentum assembly
                for (label pCorr = 0; pCorr < nPressureCorr; ++pCorr)
                {
                    #include "pEqn.H"
                }
            }

            const scalar change =
                gMax(mag(U.primitiveField() - Uprev.primitiveField())())
               /(gMax(mag(U.primitiveField())()) + velocityScale);
            info.velocityChange = change;
            if (debugOuter)
            {
                Info<< "    outer " << outer << ": max|U| " << gMax(mag(U.primitiveField())())
                    << " change " << change << " U residual " << info.momentumResidual
                    << " p residual " << info.pressureResidual << endl;
            }
            if (!finiteField(U, p, velocityScale))
            {
                break;
            }
            // Converged when the iterate has stopped moving and the Stokes
            // equations it satisfies at the start of this iteration (the
            // first inner pass's initial residuals) are solved: a small
            // change alone can be a slow SIMPLE iteration, not a solution
            if
            (
                outer >= nOuterMin && nInverted == 0
             && change < outerTolerance
             && info.momentumResidual < residualTolerance
             && info.pressureResidual < residualTolerance
            )
            {
                converged = true;
                break;
            }
            if (acceleration.active())
            {
                // The stress was not updated where the provisional positions
                // fold: the map jumped, and the history no longer describes it
                if (nInverted)
                {
                    acceleration.reset();
                }
                else
                {
                    scalarField state(packState(U, p, phi));
                    acceleration.extrapolate
                    (
                        outerResidual(U, Uprev, p, p.prevIter(), velocityScale), state
                    );
                    unpackState(state, U, p, phi);
                }
            }
        }

        if (!converged)
        {
            const scalar dt = runTime.deltaTValue();
            const bool diverged = !finiteField(U, p, velocityScale);
            const label lastOuter = min(outer, nOuterMax);
            mesh.movePoints(points0);
            U = U0;
            p = p0;
            runTime.setTime(t0, index0);
            if (elasticViscosityFactor < maxElasticViscosityFactor)
            {
                if (factorJustRelaxed)
                {
                    factorRelaxWait = min(2*factorRelaxWait, 8*relaxElasticViscosityAfter);
                }
                factorJustRelaxed = false;
                elasticViscosityFactor = min(2*elasticViscosityFactor, maxElasticViscosityFactor);
                stepsSinceFactorChange = 0;
                Info<< "    step not converged (" << lastOuter
                    << " outer iterations); retrying with elasticViscosityFactor "
                    << elasticViscosityFactor << endl;
                runTime.setDeltaT(dt);
                continue;
            }
            if (!adaptive || 0.5*dt < minDeltaT)
            {
                writeStatus
                (
                    runTime, "diverged",
                    string(diverged ? "NaN or a runaway velocity in the solution" : "outer iterations did not converge")
                  + " with deltaT = " + Foam::name(dt)
                  + (adaptive ? " (minDeltaT reached)" : " (adjustTimeStep off)")
                );
                // The restored state is the last converged step: keep it,
                // but never overwrite the initial fields
                if (runTime.timeIndex() > runTime.startTimeIndex())
                {
                    runTime.writeNow();
                }
                return 4;
            }
            Info<< "    step not converged (" << lastOuter
                << " outer iterations); retrying with deltaT = " << 0.5*dt << endl;
            runTime.setDeltaT(0.5*dt);
            continue;
        }

        // Converged: the deformation takes its new value, membrane points
        // their new positions, the fluid mesh follows
        {
            const pointField pointU
            (
                volPointInterpolation::New(mesh).interpolate(U)().primitiveField()
            );
            pointField positions
            (
                motion.advanceMembrane(points0, pointU, runTime.deltaTValue())
            );
            info.membraneHourglass =
                hourglass.apply(positions, solid.referencePoints(), motion);
            if (membraneFollowsFlux)
            {
                info.membraneFluxMismatch = fluxMotion.apply
                (
                    positions, points0, phi, runTime.deltaTValue(),
                    conserveMembraneCells, motion, info.membraneVolumeError
                );
            }
            else if (conserveMembraneCells)
            {
                info.membraneVolumeError = membraneVolumes.apply(positions, motion);
            }
            mesh.movePoints(motion.newPoints(positions));
        }

        // Moving points with interpolated velocities does not conserve the
        // enclosed volume exactly (a drift of ~0.04 % per step on the smoke
        // case); restore it by a dilation about each cell's centroid and
        // record the correction, so its size stays visible
        info.volumeCorrection = scalarList(solid.nRedCells(), Zero);
        if (conserveVolume && solid.nRedCells())
        {
            pointField corrected(mesh.points());
            for (label k = 0; k < solid.nRedCells(); ++k)
            {
                const scalar ratio = initialVolumes[k]/measures.cellVolume(k);
                motion.dilate
                (
                    corrected, solid.redCellPoints(k), measures.cellCentroid(k), Foam::cbrt(ratio)
                );
                info.volumeCorrection[k] = ratio - 1;
            }
            mesh.movePoints(corrected);
        }
        F.primitiveFieldRef() = solid.deformationGradients(mesh.points());
        F.correctBoundaryConditions();

        const scalarField cosOrtho
        (
            polyMeshTools::faceOrthogonality(mesh, mesh.faceAreas(), mesh.cellCentres())
        );
        const scalarField skew
        (
            polyMeshTools::faceSkewness
            (
                mesh, mesh.points(), mesh.faceCentres(), mesh.faceAreas(), mesh.cellCentres()
            )
        );
        const scalar maxNonOrthStep =
            radToDeg(::acos(min(1.0, max(-1.0, gMin(SubField<scalar>(cosOrtho, mesh.nInternalFaces()))))));
        const scalar maxSkewStep = gMax(skew);

        // A step that folds the mesh is retried once with half the step before
        // the run stops for remeshing: at the cells' start-up the rear's
        // concavity forms in a few ms, and a step above ~5e-4 s there turns
        // a 53 deg mesh into a 177 deg one in one step (capillary-5, with or
        // without acceleration), where half that step keeps it at 54 deg.
        // Only a jump is retried: a mesh that degrades by a degree or so per
        // step is remeshed as before (retried, it crept along the limit with
        // ever smaller steps: oxygen-6.5 went from 1e-3 to 1e-4 s).
        const bool qualityJumped =
            maxNonOrthStep - lastMaxNonOrth > foldJumpNonOrth
         || maxSkewStep - lastMaxSkew > foldJumpSkewness;
        if
        (
            (maxNonOrthStep > maxNonOrth || maxSkewStep > maxSkew) && qualityJumped
         && adaptive && !qualityRetried && 0.5*runTime.deltaTValue() >= minDeltaT
        )
        {
            const scalar dt = runTime.deltaTValue();
            mesh.movePoints(points0);
            F.primitiveFieldRef() = Fn;
            F.correctBoundaryConditions();
            U = U0;
            p = p0;
            phi = phi0;
            motion.smoothedDisplacement() = displacement0;
            runTime.setTime(t0, index0);
            runTime.setDeltaT(0.5*dt);
            qualityRetried = true;
            holdDeltaT = relaxElasticViscosityAfter;
            Info<< "    the step took the mesh to max non-orthogonality " << maxNonOrthStep
                << ", max skewness " << maxSkewStep << "; retrying with deltaT = "
                << 0.5*dt << endl;
            continue;
        }
        qualityRetried = false;
        lastMaxNonOrth = maxNonOrthStep;
        lastMaxSkew = maxSkewStep;

        #include "speciesEqn.H"

        info.deltaT = runTime.deltaTValue();
        info.outerIterations = outer;
        info.maxNonOrthogonality = maxNonOrthStep;
        info.maxSkewness = maxSkewStep;
        info.flowRate =
            outletPatch >= 0 ? measures.revolution()*gSum(phi.boundaryField()[outletPatch]) : 0;
        info.wallTime = runTime.elapsedClockTime();
        info.elasticViscosityFactor = elasticViscosityFactor;
        info.flowFrozen = false;
        if (camera) camera->record(info, points0, runTime.deltaTValue());
        measures.write(U, p, phi, info);

        Info<< "    outer iterations " << outer << ", velocity change "
            << info.velocityChange << ", max non-orthogonality "
            << info.maxNonOrthogonality << ", max skewness " << info.maxSkewness
            << nl << endl;

        if (info.maxNonOrthogonality > maxNonOrth || info.maxSkewness > maxSkew)
        {
            runTime.writeNow();
            writeStatus
            (
                runTime, "remesh",
                "mesh quality: max non-orthogonality "
              + Foam::name(info.maxNonOrthogonality) + " (limit " + Foam::name(maxNonOrth)
              + "), max skewness " + Foam::name(info.maxSkewness)
              + " (limit " + Foam::name(maxSkew) + ")"
            );
            return 3;
        }

        if (camera && camera->reachedEnd(mesh.points()))
        {
            return finishAtCapillaryEnd(runTime, *camera);
        }

        if (freezeSteadyFlow)
        {
            // the window over the next two steps' travel must see a uniform
            // wall, or the flow would be unfrozen at once
            const scalar lookAhead = 2*mag(info.cameraVelocity)*maxDeltaT;
            const scalar variation = camera->wallRadiusVariation
            (
                camera->inletPosition(mesh.points()),
                camera->outletPosition(mesh.points()) + lookAhead
            );
            if (variation <= freezeWallTolerance && info.rigidDeviation < freezeRigidTolerance)
            {
                flowFrozen = true;
                frozenSteps = 0;
                frozenVelocity = info.cameraVelocity;
                Info<< "    flow frozen: the membrane's step was within " << info.rigidDeviation
                    << " of a rigid translation; U_c = " << frozenVelocity << " m/s" << endl;
            }
        }

        runTime.write();

        factorJustRelaxed = false;
        if
        (
            elasticViscosityFactor > elasticViscosityFactor0
         && ++stepsSinceFactorChange >= factorRelaxWait
        )
        {
            elasticViscosityFactor = max(elasticViscosityFactor0, 0.5*elasticViscosityFactor);
            stepsSinceFactorChange = 0;
            factorJustRelaxed = true;
        }

        // after a step that folded the mesh, hold the step for a while
        if (holdDeltaT > 0)
        {
            --holdDeltaT;
        }
        else if (adaptive && outer < growBelow)
        {
            runTime.setDeltaT(min(1.25*runTime.deltaTValue(), maxDeltaT));
        }
        landOnEndTime(runTime);
    }

    // The end time is a write time only if it is a whole number of write
    // intervals in floating point (0.06/0.02 is not): write the final state
    // regardless, so a finished run keeps its last fields
    if (runTime.timeIndex() > runTime.startTimeIndex() && !runTime.writeTime())
    {
        runTime.writeNow();
    }
    writeStatus(runTime, "finished", "end time reached");
    Info<< "End\n" << endl;
    return 0;
}
