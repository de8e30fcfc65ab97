#include "redCellSpecies.H"
#include "hemoglobinKinetics.H"
#include "ODESolver.H"
#include "fvm.H"
#include "fvc.H"
#include "fvMatrices.H"
#include "solverRecord.H"
#include "polyPatch.H"
#include "laplacianScheme.H"
#include "IStringStream.H"

#include <chrono>

// * * * * * * * * * * * * * * * Local helpers * * * * * * * * * * * * * * * //

namespace
{

using namespace Foam;

//- zeroGradient on every patch but the constraint ones (wedge, empty, ...)
wordList speciesPatchTypes(const fvMesh& mesh)
{
    wordList types(mesh.boundary().size(), "zeroGradient");
    forAll(mesh.boundaryMesh(), patchi)
    {
        const polyPatch& pp = mesh.boundaryMesh()[patchi];
        if (polyPatch::constraintType(pp.type()))
        {
            types[patchi] = pp.type();
        }
    }
    return types;
}

bool fieldPresent(const fvMesh& mesh, const word& name)
{
    IOobject io(name, mesh.time().timeName(), mesh, IOobject::MUST_READ);
    return io.typeHeaderOk<volScalarField>(true);
}

IOobject fieldIO(const fvMesh& mesh, const word& name, const bool read)
{
    return IOobject
    (
        name, mesh.time().timeName(), mesh,
        read ? IOobject::READ_IF_PRESENT : IOobject::NO_READ,
        IOobject::AUTO_WRITE
    );
}

scalar positive(const dictionary& dict, const word& key)
{
    const scalar v = dict.get<scalar>(key);
    if (!(v > 0) || !std::isfinite(v))
    {
        FatalIOErrorInFunction(dict)
            << "speciesProperties: " << dict.dictName() << '.' << key << " = " << v
            << " must be > 0" << exit(FatalIOError);
    }
    return v;
}

} // End anonymous namespace


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::redCellSpecies::redCellSpecies
(
    const fvMesh& mesh,
    const membraneSolid& solid
)
:
    mesh_(mesh),
    solid_(solid),
    dict_
    (
        IOobject
        (
            "speciesProperties", mesh.time().constant(), mesh,
            IOobject::MUST_READ, IOobject::NO_WRITE
        )
    ),
    revolution_(1),
    chemistry_(chemistryType::kinetic),
    Dplasma_(positive(dict_.subDict("diffusivity"), "plasma")),
    Dmembrane_(positive(dict_.subDict("diffusivity"), "membrane")),
    Dcytosol_(positive(dict_.subDict("diffusivity"), "cytosol")),
    Dhemoglobin_(positive(dict_.subDict("diffusivity"), "hemoglobin")),
    wallPatch_(-1),
    wallO2_(0),
    wallTransfer_(0),
    permeableStart_(0),
    permeableEnd_(0),
    linearSolver_(dict_.subDict("linearSolver")),
    maxSubDeltaT_(dict_.getOrDefault<scalar>("maxDeltaT", GREAT)),
    beta_(0),
    a_
    (
        fieldIO(mesh, "a", true), mesh,
        dimensionedScalar("a", dimMoles/dimVolume, 0), speciesPatchTypes(mesh)
    ),
    SO2_
    (
        fieldIO(mesh, "SO2", false), mesh, dimensionedScalar("SO2", dimless, 0), "zeroGradient"
    ),
    PO2_
    (
        fieldIO(mesh, "PO2", false), mesh, dimensionedScalar("PO2", dimPressure, 0), "zeroGradient"
    ),
    lastPoints_(mesh.points()),
    lastV_(mesh.V().field()),
    balance_
    (
        IOobject
        (
            "speciesBalance", mesh.time().timeName(), "uniform", mesh,
            IOobject::READ_IF_PRESENT, IOobject::AUTO_WRITE
        )
    ),
    content_(0), wallInflowRate_(0), outflowRate_(0), stepResidual_(0), totalResidual_(0),
    hbRescale_(0),
    nOdeCalls_(0)
{
    // Wedge: full revolution over wedge angle, as redCellMeasures
    for (const point& p : mesh.points())
    {
        if (mag(p.z()) > SMALL*mag(p))
        {
            revolution_ = constant::mathematical::pi/Foam::atan2(mag(p.z()), p.y());
            break;
        }
    }

    if (!(maxSubDeltaT_ > 0))
    {
        FatalIOErrorInFunction(dict_)
            << "speciesProperties: maxDeltaT " << maxSubDeltaT_
            << ": the largest species sub-step must be > 0 [s]" << exit(FatalIOError);
    }
    const word chem(dict_.get<word>("chemistry"));
    if (chem == "kinetic") chemistry_ = chemistryType::kinetic;
    else if (chem == "equilibrium") chemistry_ = chemistryType::equilibrium;
    else if (chem == "none") chemistry_ = chemistryType::none;
    else
    {
        FatalIOErrorInFunction(dict_)
            << "speciesProperties: chemistry " << chem << ": allowed are kinetic, "
            << "equilibrium, none (dissolved O2 only)" << exit(FatalIOError);
    }

    const dictionary& wall = dict_.subDict("wall");
    const word wallName(wall.get<word>("patch"));
    wallPatch_ = mesh.boundaryMesh().findPatchID(wallName);
    if (wallPatch_ < 0)
    {
        FatalIOErrorInFunction(wall)
            << "speciesProperties: wall.patch " << wallName << " is not a patch of the mesh; "
            << "patches: " << mesh.boundaryMesh().names() << exit(FatalIOError);
    }
    wallTransfer_ = positive(wall, "barrierDiffusivity")/positive(wall, "barrierThickness");
    permeableStart_ = wall.get<scalar>("permeableStart");
    permeableEnd_ = wall.get<scalar>("permeableEnd");

    // The mechanism: its solubility is the one of every zone (hemoglobin.yaml)
    IOdictionary kineticsDict
    (
        IOobject
        (
            "hemoglobinKinetics", mesh.time().constant(), mesh,
            IOobject::MUST_READ, IOobject::NO_WRITE, false
        )
    );
    kinetics_.reset(new hemoglobinKinetics(kineticsDict, false));
    beta_ = kinetics_->o2Solubility();
    wallO2_ = beta_*wall.get<scalar>("alveolarPO2");
    if (chemistry_ == chemistryType::kinetic)
    {
        const dictionary& odeDict = dict_.subDict("ODESolver");
        const word solverName(odeDict.get<word>("solver"));
        if (!ODESolver::dictionaryConstructorTablePtr_->found(solverName))
        {
            FatalIOErrorInFunction(odeDict)
                << "unknown ODE solver " << solverName << "; valid solvers: "
                << ODESolver::dictionaryConstructorTablePtr_->sortedToc()
                << exit(FatalIOError);
        }
        ode_ = ODESolver::New(*kinetics_, odeDict);
    }

    const bool aRead = a_.headerOk();
    bool hbRead = true;
    if (chemistry_ != chemistryType::none)
    {
        const wordList& names = kinetics_->species();
        forAll(names, s)
        {
            if (s == kinetics_->o2Index()) continue;
            hbRead = hbRead && fieldPresent(mesh, names[s]);
        }
        forAll(names, s)
        {
            if (s == kinetics_->o2Index()) continue;
            hb_.append
            (
                new volScalarField
                (
                    fieldIO(mesh, names[s], hbRead), mesh,
                    dimensionedScalar(names[s], dimMoles/dimVolume, 0), speciesPatchTypes(mesh)
                )
            );
            hbIndex_.append(s);
        }
        // O2 per molecule: total O2 of a unit state of species s
        hbBound_.setSize(hbIndex_.size());
        forAll(hbIndex_, i)
        {
            scalarField unit(kinetics_->nEqns(), Zero);
            unit[hbIndex_[i]] = 1;
            hbBound_[i] = kinetics_->totalO2(unit);
        }
    }

    classifyCells();
    dtTry_.setSize(cytosolCells_.size(), 0);
    membraneFlux_.setSize(solid.nRedCells(), 0);
    cellSO2_.setSize(solid.nRedCells(), 0);
    cellPO2_.setSize(solid.nRedCells(), 0);

    initialise(aRead, hbRead);
    mesh.setFluxRequired(a_.name());

    content_ = o2Content(mesh.V().field());
    if (!balance_.found("initialContent"))
    {
        balance_.set("initialContent", content_);
        balance_.set("wallInflow", scalar(0));
        balance_.set("outflow", scalar(0));
    }
    updateObservables();

    Info<< "Species: dissolved O2 (D plasma " << Dplasma_ << ", membrane " << Dmembrane_
        << ", cytosol " << Dcytosol_ << " m^2/s)";
    if (chemistry_ != chemistryType::none)
    {
        Info<< ", " << hb_.size() << " hemoglobin species (D " << Dhemoglobin_
            << " m^2/s), chemistry " << chem;
    }
    Info<< "; " << cytosolCells_.size() << " cytosol cells; wall "
        << wallName << " permeable for " << permeableStart_ << " <= x <= " << permeableEnd_
        << " m (lab), h = " << wallTransfer_ << " m/s, beta P_A = " << wallO2_
        << " mol/m^3; O2 content " << content_ << " mol" << nl << endl;
}


Foam::autoPtr<Foam::redCellSpecies> Foam::redCellSpecies::New
(
    const fvMesh& mesh,
    const membraneSolid& solid
)
{
    IOobject io
    (
        "speciesProperties", mesh.time().constant(), mesh,
        IOobject::MUST_READ, IOobject::NO_WRITE, false
    );
    if (!io.typeHeaderOk<IOdictionary>(true))
    {
        return nullptr;
    }
    if (!IOdictionary(io).getOrDefault<bool>("active", true))
    {
        return nullptr;
    }
    return autoPtr<redCellSpecies>(new redCellSpecies(mesh, solid));
}


Foam::redCellSpecies::~redCellSpecies()
{}


// * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

void Foam::redCellSpecies::classifyCells()
{
    zoneKind_.setSize(mesh_.nCells(), 0);
    cytosolOf_.setSize(mesh_.nCells(), -1);
    DynamicList<label> cyto;
    for (label k = 0; k < solid_.nRedCells(); ++k)
    {
        for (const label c : solid_.membraneCells(k)) zoneKind_[c] = 1;
        for (const label c : solid_.cytosolCells(k))
        {
            zoneKind_[c] = 2;
            cytosolOf_[c] = k;
            cyto.append(c);
        }
    }
    cytosolCells_.transfer(cyto);
}


void Foam::redCellSpecies::initialise(const bool aRead, const bool hbRead)
{
    const dictionary& init = dict_.subDict("initialState");
    const scalar p0 = init.get<scalar>("PO2");
    const scalar pHb = init.getOrDefault<scalar>("hemoglobinPO2", p0);
    if (!aRead)
    {
        a_.primitiveFieldRef() = beta_*p0;
        a_.correctBoundaryConditions();
    }
    if (chemistry_ != chemistryType::none && !hbRead)
    {
        const scalar tetramer = positive(dict_, "tetramer");
        const scalarField ceq(kinetics_->equilibrium(pHb, tetramer));
        forAll(hb_, i)
        {
            volScalarField& h = hb_[i];
            h.primitiveFieldRef() = 0;
            for (const label c : cytosolCells_) h[c] = ceq[hbIndex_[i]];
            h.correctBoundaryConditions();
        }
        Info<< "Species: initial state PO2 " << p0 << " Pa, hemoglobin at equilibrium with "
            << pHb << " Pa (SO2 " << kinetics_->saturation(ceq) << ")" << endl;
    }
}


Foam::scalar Foam::redCellSpecies::o2Content(const scalarField& V) const
{
    scalar sum = 0;
    forAll(V, c) sum += a_[c]*V[c];
    forAll(hb_, i)
    {
        const volScalarField& h = hb_[i];
        for (const label c : cytosolCells_) sum += hbBound_[i]*h[c]*V[c];
    }
    return revolution_*sum;
}


Foam::scalarList Foam::redCellSpecies::cytosolAmounts
(
    const scalarField& h,
    const scalarField& V
) const
{
    scalarList amount(solid_.nRedCells(), Zero);
    for (const label c : cytosolCells_) amount[cytosolOf_[c]] += h[c]*V[c];
    return amount;
}


Foam::tmp<Foam::surfaceScalarField> Foam::redCellSpecies::o2Diffusivity() const
{
    scalarField D(mesh_.nCells(), Dplasma_);
    forAll(D, c)
    {
        if (zoneKind_[c] == 1) D[c] = Dmembrane_;
        else if (zoneKind_[c] == 2) D[c] = Dcytosol_;
    }
    tmp<surfaceScalarField> tDf
    (
        new surfaceScalarField
        (
            IOobject("Do2", mesh_.time().timeName(), mesh_),
            mesh_, dimensionedScalar("D", dimViscosity, 0)
        )
    );
    surfaceScalarField& Df = tDf.ref();
    const labelUList& own = mesh_.owner();
    const labelUList& nei = mesh_.neighbour();
    const scalarField& w = mesh_.weights().primitiveField();
    // w is the owner's weight (proportional to the neighbour's distance to
    // the face): the series resistance d_P/D_P + d_N/D_N over d_P + d_N is
    // (1 - w)/D_P + w/D_N
    forAll(nei, f)
    {
        Df[f] = 1/((1 - w[f])/D[own[f]] + w[f]/D[nei[f]]);
    }
    forAll(Df.boundaryField(), patchi)
    {
        const labelUList& fc = mesh_.boundary()[patchi].faceCells();
        scalarField& pD = Df.boundaryFieldRef()[patchi];
        forAll(pD, i) pD[i] = D[fc[i]];
    }
    return tDf;
}


Foam::tmp<Foam::surfaceScalarField> Foam::redCellSpecies::hemoglobinDiffusivity() const
{
    tmp<surfaceScalarField> tDf
    (
        new surfaceScalarField
        (
            IOobject("DHb", mesh_.time().timeName(), mesh_),
            mesh_, dimensionedScalar("D", dimViscosity, 0)
        )
    );
    surfaceScalarField& Df = tDf.ref();
    const labelUList& own = mesh_.owner();
    const labelUList& nei = mesh_.neighbour();
    forAll(nei, f)
    {
        const label k = cytosolOf_[own[f]];
        if (k >= 0 && cytosolOf_[nei[f]] == k) Df[f] = Dhemoglobin_;
    }
    return tDf;
}


Foam::tmp<Foam::surfaceScalarField> Foam::redCellSpecies::hemoglobinFlux
(
    const surfaceScalarField& phi
) const
{
    tmp<surfaceScalarField> tf
    (
        new surfaceScalarField
        (
            IOobject("phiHb", mesh_.time().timeName(), mesh_),
            mesh_, dimensionedScalar("phi", phi.dimensions(), 0)
        )
    );
    surfaceScalarField& f = tf.ref();
    const labelUList& own = mesh_.owner();
    const labelUList& nei = mesh_.neighbour();
    forAll(nei, i)
    {
        const label k = cytosolOf_[own[i]];
        if (k >= 0 && cytosolOf_[nei[i]] == k) f[i] = phi[i];
    }
    return tf;
}


Foam::tmp<Foam::surfaceScalarField> Foam::redCellSpecies::hemoglobinNonOrthCorrection
(
    const surfaceScalarField& DHb,
    const volScalarField& h
) const
{
    // The cell gradient (Gauss, linear) with the membrane as a wall of zero
    // normal gradient: on a face that is not inside one cytosol the face
    // value is the cell's own. The standard gradient would interpolate
    // between h in the cytosol and h = 0 in the membrane cells, so the cells
    // along the membrane would see a gradient ~ h/(2 dx) in a uniform field
    // and the correction would move Hb along the membrane
    // (docs/decisions/solver-history.md).
    const labelUList& own = mesh_.owner();
    const labelUList& nei = mesh_.neighbour();
    const vectorField& Sf = mesh_.Sf().primitiveField();
    const scalarField& w = mesh_.weights().primitiveField();
    vectorField grad(mesh_.nCells(), Zero);
    forAll(nei, f)
    {
        if (DHb[f] > 0)
        {
            const scalar hf = w[f]*h[own[f]] + (1 - w[f])*h[nei[f]];
            grad[own[f]] += Sf[f]*hf;
            grad[nei[f]] -= Sf[f]*hf;
        }
        else
        {
            grad[own[f]] += Sf[f]*h[own[f]];
            grad[nei[f]] -= Sf[f]*h[nei[f]];
        }
    }
    forAll(mesh_.boundary(), patchi)
    {
        const fvPatch& pp = mesh_.boundary()[patchi];
        const labelUList& fc = pp.faceCells();
        const vectorField& pSf = pp.Sf();
        forAll(fc, i) grad[fc[i]] += pSf[i]*h[fc[i]];
    }
    grad /= mesh_.V().field();

    // As correctedSnGrad: D |S| k . (gradient interpolated to the face)
    tmp<surfaceScalarField> tcorr
    (
        new surfaceScalarField
        (
            IOobject("nonOrthCorrHb", mesh_.time().timeName(), mesh_),
            mesh_, dimensionedScalar("corr", dimMoles/dimTime, 0)
        )
    );
    surfaceScalarField& corr = tcorr.ref();
    const vectorField& k = mesh_.nonOrthCorrectionVectors().primitiveField();
    const scalarField& magSf = mesh_.magSf().primitiveField();
    forAll(nei, f)
    {
        if (DHb[f] > 0)
        {
            corr[f] = DHb[f]*magSf[f]*(k[f] & (w[f]*grad[own[f]] + (1 - w[f])*grad[nei[f]]));
        }
    }
    return tcorr;
}


void Foam::redCellSpecies::equilibrate(scalarField& c) const
{
    const hemoglobinKinetics& kin = kinetics_();
    const label o2 = kin.o2Index();
    const scalar total = kin.totalO2(c);
    const scalar tetramer = kin.totalTetramer(c);
    if (!(tetramer > 0)) return;

    // g(p) = total O2 of the equilibrium state at PO2 p minus the cell's:
    // increasing in p, g(0) <= 0 <= g(total/beta). Newton from the cell's
    // own PO2, kept inside the bracket by bisection.
    auto g = [&](const scalar p)
    {
        return kin.totalO2(kin.equilibrium(p, tetramer)()) - total;
    };
    scalar lo = 0, hi = total/beta_;
    scalar p = min(max(kin.pO2(c), lo), hi);
    const scalar tol = 1e-14*total;
    for (label it = 0; it < 200; ++it)
    {
        const scalar gp = g(p);
        if (mag(gp) <= tol) break;
        if (gp > 0) hi = p; else lo = p;
        const scalar dp = max(1e-7*p, 1e-9);
        const scalar slope = (g(p + dp) - gp)/dp;
        scalar next = (slope > 0) ? p - gp/slope : 0.5*(lo + hi);
        if (!(next > lo && next < hi)) next = 0.5*(lo + hi);
        if (hi - lo <= 1e-15*hi) { p = next; break; }
        p = next;
    }
    c = kin.equilibrium(p, tetramer);
    // Put the root's residual into the free O2, so that total O2 is
    // conserved to round-off
    c[o2] += total - kin.totalO2(c);
}


void Foam::redCellSpecies::react(const scalar dt)
{
    if (chemistry_ == chemistryType::none) return;
    const hemoglobinKinetics& kin = kinetics_();
    const label o2 = kin.o2Index();
    scalarField c(kin.nEqns());
    nOdeCalls_ = 0;
    forAll(cytosolCells_, j)
    {
        const label cell = cytosolCells_[j];
        c[o2] = a_[cell];
        forAll(hb_, i) c[hbIndex_[i]] = hb_[i][cell];
        if (chemistry_ == chemistryType::kinetic)
        {
            kin.solve(c, dt, ode_(), dtTry_[j]);
            ++nOdeCalls_;
        }
        else
        {
            equilibrate(c);
        }
        a_[cell] = c[o2];
        forAll(hb_, i) hb_[i][cell] = c[hbIndex_[i]];
    }
    a_.correctBoundaryConditions();
    forAll(hb_, i) hb_[i].correctBoundaryConditions();
}


void Foam::redCellSpecies::updateObservables()
{
    PO2_.primitiveFieldRef() = a_.primitiveField()/beta_;
    PO2_.correctBoundaryConditions();
    SO2_.primitiveFieldRef() = 0;
    const scalarField& V = mesh_.V();
    scalarList vol(solid_.nRedCells(), Zero);
    cellSO2_ = Zero;
    cellPO2_ = Zero;
    if (chemistry_ != chemistryType::none)
    {
        const scalar sites = kinetics_->sitesPerTetramer();
        for (const label c : cytosolCells_)
        {
            scalar bound = 0, tetramer = 0;
            forAll(hb_, i)
            {
                bound += (hbBound_[i])*hb_[i][c];
                tetramer += hb_[i][c];
            }
            SO2_[c] = tetramer > 0 ? bound/(sites*tetramer) : 0;
        }
    }
    for (const label c : cytosolCells_)
    {
        const label k = cytosolOf_[c];
        vol[k] += V[c];
        cellSO2_[k] += V[c]*SO2_[c];
        cellPO2_[k] += V[c]*PO2_[c];
    }
    forAll(vol, k)
    {
        if (vol[k] > 0)
        {
            cellSO2_[k] /= vol[k];
            cellPO2_[k] /= vol[k];
        }
    }
    SO2_.correctBoundaryConditions();
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

Foam::tmp<Foam::surfaceScalarField> Foam::redCellSpecies::meshFlux() const
{
    const scalar rDeltaT = 1/mesh_.time().deltaTValue();
    tmp<surfaceScalarField> tphi
    (
        new surfaceScalarField
        (
            IOobject("meshSweepFlux", mesh_.time().timeName(), mesh_),
            mesh_, dimensionedScalar("phi", dimVolume/dimTime, 0)
        )
    );
    surfaceScalarField& phi = tphi.ref();
    const faceList& faces = mesh_.faces();
    const pointField& newPoints = mesh_.points();
    forAll(mesh_.neighbour(), f)
    {
        phi[f] = rDeltaT*faces[f].sweptVol(lastPoints_, newPoints);
    }
    forAll(phi.boundaryField(), patchi)
    {
        scalarField& pphi = phi.boundaryFieldRef()[patchi];
        const label start = mesh_.boundary()[patchi].patch().start();
        forAll(pphi, i)
        {
            pphi[i] = rDeltaT*faces[start + i].sweptVol(lastPoints_, newPoints);
        }
    }
    return tphi;
}


void Foam::redCellSpecies::subStep
(
    const surfaceScalarField& phiConvect,
    const scalar wallLabOffset,
    const scalar dt,
    const scalarField& V0,
    const scalarField& V,
    scalar& wallIn,
    scalar& out,
    scalarList& membraneAmount
)
{
    // the record of the step's solves grows with their square otherwise
    forgetSolverPerformance(mesh_);

    typedef std::chrono::steady_clock clock;
    const auto seconds = [](const clock::time_point from)
    {
        return std::chrono::duration<double>(clock::now() - from).count();
    };

    // -- dissolved O2 ---------------------------------------------------------
    const scalarField a0(a_.primitiveField());
    const surfaceScalarField Df(o2Diffusivity());
    fvScalarMatrix aEqn
    (
        fvm::div(phiConvect, a_, "div(phiRel,a)")
      - fvm::laplacian(Df, a_, "laplacian(D,a)")
    );
    aEqn.diag() += V/dt;
    aEqn.source() += a0*V0/dt;

    // Robin wall flux where the lab position is permeable
    const fvPatch& wall = mesh_.boundary()[wallPatch_];
    const labelUList& wallCells = wall.faceCells();
    const vectorField& Cf = wall.Cf();
    const vectorField nf(wall.nf());
    const scalarField& magSf = wall.magSf();
    const scalarField& Dwall = Df.boundaryField()[wallPatch_];
    scalarField K(wall.size(), Zero);
    forAll(K, i)
    {
        const scalar x = Cf[i].x() + wallLabOffset;
        if (x >= permeableStart_ && x <= permeableEnd_)
        {
            const label c = wallCells[i];
            const scalar delta = mag(nf[i] & (Cf[i] - mesh_.C()[c]));
            K[i] = magSf[i]/(1/wallTransfer_ + delta/Dwall[i]);
            aEqn.diag()[c] += K[i];
            aEqn.source()[c] += K[i]*wallO2_;
        }
    }
    aEqn.solve(linearSolver_);

    scalar in = 0;
    forAll(K, i)
    {
        if (K[i] > 0) in += K[i]*(wallO2_ - a_[wallCells[i]]);
    }
    wallIn += revolution_*dt*in;

    // Transport fluxes (convective + diffusive, owner to neighbour) of the
    // solved equation: through the boundary and through the membranes
    const surfaceScalarField aFlux(aEqn.flux());
    scalar through = 0;
    forAll(aFlux.boundaryField(), patchi)
    {
        through += sum(aFlux.boundaryField()[patchi]);
    }
    out += revolution_*dt*through;
    for (label k = 0; k < solid_.nRedCells(); ++k)
    {
        scalar into = 0;
        for (const label f : solid_.outerFaces(k))
        {
            into += (zoneKind_[mesh_.owner()[f]] == 1 ? -aFlux[f] : aFlux[f]);
        }
        membraneAmount[k] += revolution_*dt*into;
    }

    // -- hemoglobin -----------------------------------------------------------
    if (hb_.size())
    {
        const surfaceScalarField DHb(hemoglobinDiffusivity());
        const surfaceScalarField phiHb(hemoglobinFlux(phiConvect));

        // Space-conservation defect of the Hb fluxes, per cell [m^3/s]:
        //     (V - V0)/dt + sum_f phiHb_f
        // Over all faces the relative flux closes it (div phi = 0), but Hb
        // sees no flux through the membrane-cytosol faces, and these faces
        // do not move with the fluid flux (membrane points move with
        // interpolated velocities, then the membrane-cell volume projection
        // and the whole-cell dilation move them again; its size:
        // docs/decisions/solver-history.md). The cytosol is incompressible and
        // the membrane impermeable to Hb, so this volume change is the
        // mesh's, not the material's: subtracting h_P times the defect turns
        // the equation into the non-conservative form
        //     V0 (h - h0)/dt + sum_f phiHb_f (h_f - h_P) - diffusion = 0,
        // (ddt(h) + u_rel . grad h), under which a uniform h stays uniform
        // whatever the mesh does.
        scalarField defect((V - V0)/dt);
        {
            const labelUList& own = mesh_.owner();
            const labelUList& nei = mesh_.neighbour();
            forAll(nei, f)
            {
                defect[own[f]] += phiHb[f];
                defect[nei[f]] -= phiHb[f];
            }
        }

        // Uncorrected Laplacian plus the non-orthogonal correction with a
        // gradient that respects the membrane (hemoglobinNonOrthCorrection):
        // the scheme is fixed here, not read from fvSchemes
        IStringStream schemeSpec("Gauss linear uncorrected");
        tmp<fv::laplacianScheme<scalar, scalar>> laplacianHb
        (
            fv::laplacianScheme<scalar, scalar>::New(mesh_, schemeSpec)
        );

        forAll(hb_, i)
        {
            volScalarField& h = hb_[i];
            const scalarField h0(h.primitiveField());
            const scalarList before(cytosolAmounts(h0, V0));
            fvScalarMatrix hEqn
            (
                fvm::div(phiHb, h, "div(phiHb,Hb)")
              - laplacianHb.ref().fvmLaplacian(DHb, h)
              - fvc::div(hemoglobinNonOrthCorrection(DHb, h))
            );
            hEqn.diag() += V/dt - defect;
            hEqn.source() += h0*V0/dt;
            hEqn.solve(linearSolver_);

            // The non-conservative form changes the amount of Hb in a cell by
            // dt sum_c h_c defect_c: restore each species' amount per red cell
            // (so heme and the O2 bound to Hb are conserved, and the O2
            // balance is unaffected); a uniform factor keeps a uniform field
            // uniform. Its size is logged.
            const scalarList after(cytosolAmounts(h.primitiveField(), V));
            forAll(after, k)
            {
                if (!(after[k] > 0)) continue;
                const scalar factor = before[k]/after[k];
                for (const label c : solid_.cytosolCells(k)) h[c] *= factor;
                hbRescale_ = max(hbRescale_, mag(factor - 1));
            }
            h.correctBoundaryConditions();
        }
    }

    // -- reactions ------------------------------------------------------------
    const clock::time_point reacting = clock::now();
    react(dt);
    reactionWallTime_ += seconds(reacting);

}


void Foam::redCellSpecies::solve
(
    const surfaceScalarField& phiConvect,
    const scalar wallLabOffset
)
{
    typedef std::chrono::steady_clock clock;
    const clock::time_point started = clock::now();
    const auto seconds = [](const clock::time_point from)
    {
        return std::chrono::duration<double>(clock::now() - from).count();
    };
    const scalar dt = mesh_.time().deltaTValue();
    const scalarField& V = mesh_.V();
    const scalarField V0(lastV_);
    const scalar before = o2Content(V0);

    // Equal sub-steps of at most maxDeltaT, on the step's final mesh with the
    // cell volumes going linearly from V0 to V (their change per unit time is
    // the mesh flux's divergence, the same in every sub-step)
    nSubSteps_ = max(label(1), label(std::ceil(dt/maxSubDeltaT_*(1 - 1e-9))));
    scalar wallIn = 0, out = 0;
    scalarList membraneAmount(solid_.nRedCells(), Zero);
    hbRescale_ = 0;
    reactionWallTime_ = 0;
    for (label i = 1; i <= nSubSteps_; ++i)
    {
        const scalarField Vstart(V0 + (scalar(i - 1)/nSubSteps_)*(V - V0));
        const scalarField Vend(V0 + (scalar(i)/nSubSteps_)*(V - V0));
        subStep
        (
            phiConvect, wallLabOffset, dt/nSubSteps_, Vstart, Vend,
            wallIn, out, membraneAmount
        );
    }
    forAll(membraneFlux_, k)
    {
        membraneFlux_[k] = membraneAmount[k]/dt;
    }

    // -- balance --------------------------------------------------------------
    content_ = o2Content(V);
    wallInflowRate_ = wallIn/dt;
    outflowRate_ = out/dt;
    stepResidual_ = (content_ - before - wallIn + out)/max(content_, VSMALL);
    const scalar cumIn = balance_.get<scalar>("wallInflow") + wallIn;
    const scalar cumOut = balance_.get<scalar>("outflow") + out;
    balance_.set("wallInflow", cumIn);
    balance_.set("outflow", cumOut);
    totalResidual_ =
        (content_ - balance_.get<scalar>("initialContent") - cumIn + cumOut)
       /max(content_, VSMALL);

    lastPoints_ = mesh_.points();
    lastV_ = V;
    updateObservables();
    solveWallTime_ = seconds(started);

    Info<< "    species: O2 content " << content_ << " mol, wall inflow " << wallInflowRate_
        << " mol/s, outflow " << outflowRate_ << " mol/s, balance residual "
        << stepResidual_ << " (step) " << totalResidual_ << " (run), "
        << nSubSteps_ << " sub-steps";
    if (hb_.size())
    {
        Info<< ", Hb rescale " << hbRescale_;
    }
    if (solid_.nRedCells())
    {
        Info<< ", SO2 " << cellSO2_;
    }
    Info<< endl;
}


Foam::wordList Foam::redCellSpecies::columnNames() const
{
    DynamicList<word> names
    ({
        "o2_content_mol", "o2_wall_inflow_mol_s", "o2_outflow_mol_s",
        "o2_balance_step", "o2_balance_run",
        "species_wall_time_s", "reaction_wall_time_s", "species_substeps"
    });
    for (label k = 0; k < solid_.nRedCells(); ++k)
    {
        const word s("_" + Foam::name(k));
        names.append("so2" + s);
        names.append("po2_Pa" + s);
        names.append("o2_membrane_flux_mol_s" + s);
    }
    return wordList(names);
}


Foam::scalarList Foam::redCellSpecies::columnValues() const
{
    DynamicList<scalar> v
    ({
        content_, wallInflowRate_, outflowRate_, stepResidual_, totalResidual_,
        solveWallTime_, reactionWallTime_, scalar(nSubSteps_)
    });
    for (label k = 0; k < solid_.nRedCells(); ++k)
    {
        v.append(cellSO2_[k]);
        v.append(cellPO2_[k]);
        v.append(membraneFlux_[k]);
    }
    return scalarList(v);
}
