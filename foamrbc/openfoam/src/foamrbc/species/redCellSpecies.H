/*---------------------------------------------------------------------------*\
Class
    Foam::redCellSpecies

Description
    Dissolved O2 and hemoglobin in rbcFoam (constant/speciesProperties; see
    docs/method/oxygen.md).

    Fields: dissolved O2 `a` [mol/m^3] in every zone; the hemoglobin species
    of the mechanism (constant/hemoglobinKinetics: H0_T .. H4_R) [mol/m^3]
    in the cytosol cells only (zero elsewhere). Output fields SO2 (cytosol,
    0 elsewhere) and PO2 = a/beta [Pa].

    One step, after the flow has converged and the mesh has moved (Lie
    splitting, transport first, then reactions):

    1. transport on the moving mesh, implicit Euler in conservative form
           (a V - a0 V0)/dt + sum_f F_f a_f - sum_f D_f |S_f| snGrad(a) = wall
       with V0 the cell volumes at the previous species step, F the flux of
       the material relative to the moving faces (an input: lab frame
       phi - meshFlux(), camera frame the same with the camera's fluxes),
       D_f the harmonic mean of the cell diffusivities (D plasma, membrane,
       cytosol: exact for two slabs in series across a zone interface). The
       same for each hemoglobin species in the cytosol, with D_hemoglobin
       on faces between two cells of the same cytosol and nothing (no
       diffusion, no convection) through any other face: no Hb crosses the
       membrane. Two consequences are handled so that a uniform Hb field
       stays uniform (docs/method/oxygen.md "Transport"; docs/decisions/oxygen.md): the membrane-cytosol faces
       do not move exactly with the fluid, so the cytosol cells' volume
       change is not matched by the Hb fluxes; Hb takes the non-conservative
       form (minus h_P times that mismatch: the volume change is the mesh's)
       and each species is rescaled per red cell to its amount before the
       step (conserving heme and bound O2; the factor is logged). And the
       non-orthogonal correction of the Hb Laplacian uses a gradient with
       zero normal gradient at the membrane, not one interpolated towards
       the Hb-free membrane cells.
       Wall: the Robin flux h (beta P_A - a_wall), h = D_barrier/tau_ac, on
       the wall faces whose lab position x + wallLabOffset lies in the
       permeable stretch, eliminated exactly with the half-cell resistance:
       K = |S|/(1/h + delta/D_cell), flux = K (beta P_A - a_P). Other patches
       are zeroGradient: no diffusive flux through inlet and outlet.
    2. reactions per cytosol cell: the state [a, H...] over dt with the
       stiff ODE solver of the mechanism (hemoglobinKinetics, one solver for
       every cell, a sub-step estimate kept per cell), or, with chemistry
       equilibrium, total O2 (free + bound) redistributed onto the
       equilibrium curve at the cell's heme.

    Sub-steps (maxDeltaT): the splitting error is large at a flow step of
    1 ms. Split off, a transport step fills the cytosol's small free-O2
    capacity near the membrane and the gradient that drives the uptake
    collapses within the step ((1 um)^2/D ~ 1 ms), while the reactions would
    have kept binding: the SO2 gained falls short, first order in the step
    (docs/decisions/solver-history.md). Each
    flow step is therefore split into equal species sub-steps of at most
    maxDeltaT (docs/method/oxygen.md "Species sub-steps"). A linearised-equilibrium
    buffer in the transport step instead overshot near saturation, where
    binding is slow (few free sites): PO2 rose above the alveolar 100 mmHg.

    Why Lie with the reactions last: the reactions are much faster than a
    flow step (O2 binding ~ µs, R/T switching ~ 20 µs, dt ~ 0.1 ms), so a
    step that ends on the reaction sub-step leaves each cell on the
    reaction's slow manifold, as the physical state is; Strang splitting
    would cost two ODE integrations per step and does not keep its second
    order for such stiff reactions (order reduction). The splitting error
    is first order in dt and is measured in tests/test_rbcfoam_oxygen.py.

    Conservation: both sub-steps conserve O2 (free + bound) and heme up to
    the linear solver's tolerance (transport: fluxes are face-antisymmetric)
    and round-off (reactions: linear invariants). The balance
        O2 now - O2 before - wall inflow + outflow through the other patches
    is written per step (and cumulated since the start of the run, kept in
    <time>/uniform/speciesBalance for restarts) relative to the O2 content.

SourceFiles
    redCellSpecies.C
\*---------------------------------------------------------------------------*/

#ifndef foamrbc_redCellSpecies_H
#define foamrbc_redCellSpecies_H

#include "fvMesh.H"
#include "volFields.H"
#include "surfaceFields.H"
#include "membraneSolid.H"
#include "IOdictionary.H"
#include "PtrList.H"

namespace Foam
{

class hemoglobinKinetics;
class ODESolver;

class redCellSpecies
{
public:

    enum class chemistryType { none, kinetic, equilibrium };

private:

    const fvMesh& mesh_;
    const membraneSolid& solid_;
    IOdictionary dict_;
    scalar revolution_;

    chemistryType chemistry_;

    // Diffusivities [m^2/s]
    scalar Dplasma_, Dmembrane_, Dcytosol_, Dhemoglobin_;

    // Wall (alveolar) condition
    label wallPatch_;
    scalar wallO2_;          // beta P_A [mol/m^3]
    scalar wallTransfer_;    // h = D_barrier/tau_ac [m/s]
    scalar permeableStart_, permeableEnd_;  // lab x [m]

    dictionary linearSolver_;

    //- Largest species sub-step [s] (speciesProperties maxDeltaT; default:
    //  one sub-step per flow step) and the count of the last step
    scalar maxSubDeltaT_;
    label nSubSteps_ = 1;

    autoPtr<hemoglobinKinetics> kinetics_;
    autoPtr<ODESolver> ode_;
    scalar beta_;            // O2 solubility [mol/(m^3 Pa)]

    volScalarField a_;
    PtrList<volScalarField> hb_;
    labelList hbIndex_;      // state-vector index of hb_[i]
    scalarList hbBound_;     // O2 bound per molecule of hb_[i]
    volScalarField SO2_;
    volScalarField PO2_;

    // Cytosol cells (all red cells) and the red cell of each mesh cell
    // in a cytosol (-1 elsewhere)
    labelList cytosolCells_;
    labelList cytosolOf_;
    labelList zoneKind_;     // 0 plasma, 1 membrane, 2 cytosol
    scalarField dtTry_;      // ODE sub-step estimate per cytosol cell

    // Mesh at the previous species step
    pointField lastPoints_;
    scalarField lastV_;

    // Balance, restart-safe
    IOdictionary balance_;

    // Results of the last step (for the CSV)
    scalar content_, wallInflowRate_, outflowRate_, stepResidual_, totalResidual_;

    //- Wall-clock time of the last step's species solve and of its
    //  reactions alone [s]: what the species cost on top of the flow
    scalar solveWallTime_ = 0, reactionWallTime_ = 0;
    scalar hbRescale_;       // max |factor - 1| of the per-cell Hb rescale
    scalarList membraneFlux_, cellSO2_, cellPO2_;
    label nOdeCalls_;


    //- Kind of zone of each cell
    void classifyCells();

    //- Initial state (PO2 everywhere, Hb at equilibrium) where no field was read
    void initialise(const bool aRead, const bool hbRead);

    //- Free + bound O2 [mol, full revolution] with cell volumes V
    scalar o2Content(const scalarField& V) const;

    //- Face diffusivities: harmonic mean of the cells' D across a face
    tmp<surfaceScalarField> o2Diffusivity() const;

    //- D_hemoglobin on faces inside one cytosol, 0 elsewhere
    tmp<surfaceScalarField> hemoglobinDiffusivity() const;

    //- The flux restricted to faces inside one cytosol
    tmp<surfaceScalarField> hemoglobinFlux(const surfaceScalarField& phi) const;

    //- Non-orthogonal correction flux of the Hb Laplacian, with the gradient
    //  of h taken as zero-normal-gradient at the membrane
    tmp<surfaceScalarField> hemoglobinNonOrthCorrection
    (
        const surfaceScalarField& DHb,
        const volScalarField& h
    ) const;

    //- Amount of h in each red cell's cytosol with cell volumes V
    scalarList cytosolAmounts(const scalarField& h, const scalarField& V) const;

    //- Transport then reactions over dt, the cell volumes going from V0 to
    //  V; adds the O2 through the wall, out through the other patches and
    //  into each red cell [mol]
    void subStep
    (
        const surfaceScalarField& phiConvect,
        const scalar wallLabOffset,
        const scalar dt,
        const scalarField& V0,
        const scalarField& V,
        scalar& wallIn,
        scalar& out,
        scalarList& membraneAmount
    );

    //- Reaction sub-step over dt
    void react(const scalar dt);

    //- Cell state onto the equilibrium curve at its total O2 and heme
    void equilibrate(scalarField& c) const;

    //- SO2, PO2 fields and per-cell means
    void updateObservables();

    //- No copy
    redCellSpecies(const redCellSpecies&) = delete;
    void operator=(const redCellSpecies&) = delete;

public:

    //- Construct from constant/speciesProperties
    redCellSpecies(const fvMesh& mesh, const membraneSolid& solid);

    //- The species model if constant/speciesProperties exists and says
    //  active yes, else null (nothing else is created)
    static autoPtr<redCellSpecies> New(const fvMesh& mesh, const membraneSolid& solid);

    ~redCellSpecies();


    //- Volume swept by each face from the previous species step's points
    //  to the current ones, per unit time of the current step [m^3/s]:
    //  the mesh flux whose divergence is (V - V0)/dt
    tmp<surfaceScalarField> meshFlux() const;

    //- Advance one step of the current deltaT.
    //  phiConvect: volume flux of the material through the moving faces
    //      (lab frame ALE: phi - meshFlux(); the camera passes its own)
    //  wallLabOffset: added to the wall face x to get the lab position that
    //      is tested against the permeable stretch (lab frame: 0; camera: m_c)
    void solve(const surfaceScalarField& phiConvect, const scalar wallLabOffset);

    //- Column names / values of the last step for steps.csv
    wordList columnNames() const;
    scalarList columnValues() const;

    const volScalarField& a() const { return a_; }
};

} // End namespace Foam

#endif
