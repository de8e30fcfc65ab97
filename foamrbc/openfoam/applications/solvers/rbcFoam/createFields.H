// Fields and models of rbcFoam: one velocity and one pressure over plasma,
// membrane and cytosol; the elastic stress lives in the membrane cells.

Info<< "Reading field p (dynamic pressure, Pa)\n" << endl;
volScalarField p
(
    IOobject("p", runTime.timeName(), mesh, IOobject::MUST_READ, IOobject::AUTO_WRITE),
    mesh
);

Info<< "Reading field U\n" << endl;
volVectorField U
(
    IOobject("U", runTime.timeName(), mesh, IOobject::MUST_READ, IOobject::AUTO_WRITE),
    mesh
);

surfaceScalarField phi
(
    IOobject("phi", runTime.timeName(), mesh, IOobject::READ_IF_PRESENT, IOobject::AUTO_WRITE),
    fvc::flux(U)
);

membraneSolid solid(mesh);
// Standard ALE, or the camera frame when constant/cameraProperties says so
autoPtr<membraneMeshMotion> motionPtr(cameraMeshMotion::New(mesh, solid));
membraneMeshMotion& motion = motionPtr();
membraneCellVolumes membraneVolumes(mesh, solid, membraneSolid::initialPoints(mesh));
const membraneHourglass hourglass(membraneVolumes, hourglassDamping);
const membraneFluxMotion fluxMotion
(
    membraneVolumes, solid, membraneSolid::initialPoints(mesh), membraneFluxModes
);
const cameraMeshMotion* camera = dynamic_cast<const cameraMeshMotion*>(&motion);
redCellMeasures measures(mesh, solid, camera != nullptr);

// Viscosity per zone: plasma, cytosol_k, membrane_k (transportProperties)
IOdictionary transportProperties
(
    IOobject("transportProperties", runTime.constant(), mesh, IOobject::MUST_READ)
);
volScalarField mu
(
    IOobject("mu", runTime.timeName(), mesh),
    mesh,
    dimensionedScalar("mu", dimDynamicViscosity, 0),
    "zeroGradient"
);
{
    const dictionary& zoneMu = transportProperties.subDict("zones");
    auto viscosity = [&](const word& kind)
    {
        const scalar value = zoneMu.subDict(kind).get<scalar>("mu");
        if (value <= 0)
        {
            FatalIOErrorInFunction(zoneMu)
                << "transportProperties: zones." << kind << ".mu = " << value
                << " must be > 0 [Pa s]" << exit(FatalIOError);
        }
        return value;
    };
    const scalar muPlasma = viscosity("plasma");
    const scalar muCytosol = viscosity("cytosol");
    const scalar muMembrane = viscosity("membrane");
    mu.primitiveFieldRef() = muPlasma;
    for (label k = 0; k < solid.nRedCells(); ++k)
    {
        for (const label c : solid.cytosolCells(k)) mu[c] = muCytosol;
        for (const label c : solid.membraneCells(k)) mu[c] = muMembrane;
    }
    mu.correctBoundaryConditions();
}

// Elastic extra stress and the implicit elastic viscosity eta = 2 W1 dt
volSymmTensorField tau
(
    IOobject("tauElastic", runTime.timeName(), mesh, IOobject::NO_READ, IOobject::AUTO_WRITE),
    mesh,
    dimensionedSymmTensor("tau", dimPressure, Zero),
    "zeroGradient"
);
// Deformation gradient of the membrane cells, from their points and the
// points' reference positions (constant/pointReference), after every step:
// the stress always reflects the shape the mesh has. (Integrating F from the
// velocity gradient instead drifted away from the points, unresisted: a 30 %
// inflated shell stopped with det F = 2.7.) The start time may prescribe F
// (a verification case's exact initial deformation); a restart reads the F
// it wrote, which is that time's points' own.
volTensorField F
(
    IOobject("F", runTime.timeName(), mesh, IOobject::READ_IF_PRESENT, IOobject::AUTO_WRITE),
    mesh,
    dimensionedTensor("I", dimless, tensor::I),
    "zeroGradient"
);
if (!F.headerOk())
{
    F.primitiveFieldRef() = solid.deformationGradients(mesh.points());
    F.correctBoundaryConditions();
}

volScalarField secantModulus
(
    IOobject("secantModulus", runTime.timeName(), mesh),
    mesh,
    dimensionedScalar("G", dimPressure, 0),
    "zeroGradient"
);

// Elastic force as a face "flux" (N/m^3 x m^2): enters the pressure equation
// and, reconstructed, the momentum equation, so that at rest it is balanced
// by the pressure gradient at faces (elasticForceFlux says how)
elasticForceFlux forceFlux(mesh, solid);
surfaceScalarField phiForce
(
    IOobject("phiElastic", runTime.timeName(), mesh),
    mesh,
    dimensionedScalar("f", dimForce/dimVolume*dimArea, 0)
);

mesh.setFluxRequired(p.name());

// Volume of each red cell (membrane + cytosol) on the initial mesh, kept in
// constant/ so that a restarted run conserves the same volume
scalarIOList initialVolumes
(
    IOobject
    (
        "redCellVolumes0", runTime.constant(), mesh,
        IOobject::READ_IF_PRESENT, IOobject::NO_WRITE
    ),
    scalarList()
);
if (initialVolumes.size() != solid.nRedCells())
{
    initialVolumes.setSize(solid.nRedCells());
    for (label k = 0; k < solid.nRedCells(); ++k)
    {
        initialVolumes[k] = measures.cellVolume(k);
    }
    initialVolumes.write();
}

label pRefCell = 0;
scalar pRefValue = 0;
setRefCell(p, mesh.solutionDict().subDict("RBC"), pRefCell, pRefValue);
