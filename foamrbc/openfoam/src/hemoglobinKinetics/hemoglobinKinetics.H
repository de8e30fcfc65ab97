/*---------------------------------------------------------------------------*\
    hemoglobinKinetics — part of foamrbc

Class
    Foam::hemoglobinKinetics

Description
    Mass-action kinetics of hemoglobin and dissolved O2 (the two-state MWC
    scheme of foamrbc/chemistry/hemoglobin.yaml) as an ODESystem for
    OpenFOAM's libODE solvers (seulex, rodas23, Rosenbrock34, ...).

    Reads the coefficient dictionary that foamrbc.chemistry.foam_export
    generates from the mechanism (constant/hemoglobinKinetics):

        species      11(O2 H0_T ... H4_R);   // state-vector order
        boundO2      11(0 0 1 2 3 4 ...);    // O2 bound per molecule
        o2Index      0;                      // dissolved O2
        nReactions   26;
        reactantA    26(...);  reactantB 26(...);   // species index, -1: none
        productA     26(...);  productB  26(...);
        rateConstant 26(...);  // SI: m^3/(mol s) if reactantB >= 0, else 1/s
        parameters   { beta 1.005e-05; ... }        // [O2] = beta PO2, mol/(m^3 Pa)

    rate_r = rateConstant[r] c[reactantA[r]] c[reactantB[r]].  Every species
    other than dissolved O2 is a hemoglobin tetramer; the fully liganded one
    has the largest boundO2, which is therefore the number of O2 sites per
    tetramer (4), and SO2 = sum(boundO2 h)/(sites sum(h)).

    The state of one cytosol cell is the concentration vector c [mol/m^3].
    The object holds coefficients only, no per-cell state, so one instance
    (and one ODESolver built on it) serves every cell: rbcFoam keeps c and
    the sub-step estimate dtTry per cell and calls solve() cell by cell.

    Concentrations are never clipped at zero: every step of the linearly
    implicit solvers is a linear combination of f and J k, and tetramers and
    total O2 are linear invariants of every reaction (checked on reading),
    so the solvers conserve them to round-off; clipping would break that.

    In fixed-PO2 mode the dissolved O2 is a boundary value: its derivative
    and its Jacobian row are zero.  With [O2] constant the bimolecular rates
    k[O2][H] are exactly first order in H, so this is the infinite
    reservoir, not an approximation of it.

SourceFiles
    hemoglobinKinetics.C

\*---------------------------------------------------------------------------*/

#ifndef hemoglobinKinetics_H
#define hemoglobinKinetics_H

#include "ODESystem.H"
#include "ODESolver.H"
#include "dictionary.H"
#include "wordList.H"
#include "labelList.H"
#include "scalarList.H"

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

namespace Foam
{

/*---------------------------------------------------------------------------*\
                     Class hemoglobinKinetics Declaration
\*---------------------------------------------------------------------------*/

class hemoglobinKinetics
:
    public ODESystem
{
    // Private data

        //- Species, in state-vector order
        wordList species_;

        //- Index of dissolved O2
        label o2Index_;

        //- O2 bound per molecule (0 for dissolved O2)
        scalarList boundO2_;

        //- O2 sites per tetramer: the largest boundO2
        scalar sitesPerTetramer_;

        //- O2 solubility beta [mol/(m^3 Pa)]: [O2] = beta PO2
        scalar o2Solubility_;

        //- Rate constants, SI: (mol/m^3)^(1 - order)/s
        scalarList k_;

        //- Reactants of reaction r: up to two species indices (-1: none);
        //  a species listed twice is second order in it
        labelList reactantA_;
        labelList reactantB_;

        //- Products, as in the dictionary (for messages; the rates use
        //  the net stoichiometry below)
        labelList productA_;
        labelList productB_;

        //- Net stoichiometry (products - reactants) of reaction r, sparse:
        //  entries changeStart_[r] .. changeStart_[r+1]-1
        labelList changeStart_;
        labelList changeSpecies_;
        scalarList changeCoeff_;

        //- Hold dissolved O2 fixed (infinite reservoir)
        bool fixedO2_;

        //- Work space of stationary(): net and gross rate per species
        mutable scalarField net_;
        mutable scalarField gross_;

        //- Work counters, for the cost figures of the benchmarks
        mutable label nDerivatives_;
        mutable label nJacobians_;
        mutable label nStationary_;

        //- A net rate below this many eps times the sum of the magnitudes
        //  of its terms is round-off (see the .C file)
        static const scalar stationaryRoundoff_;


    // Private Member Functions

        //- Read and check the flat reaction lists
        void readReactions(const dictionary& dict);

        //- Fail unless every reaction conserves tetramers and total O2
        void checkConservation(const dictionary& dict) const;

        //- "A + B => C" of reaction r, for messages
        string equation(const label r) const;

        //- Rate of reaction r at c [mol/(m^3 s)]
        inline scalar rate(const label r, const scalarField& c) const
        {
            const label b = reactantB_[r];
            return k_[r]*c[reactantA_[r]]*(b < 0 ? scalar(1) : c[b]);
        }

        //- No copy construct
        hemoglobinKinetics(const hemoglobinKinetics&) = delete;

        //- No copy assignment
        void operator=(const hemoglobinKinetics&) = delete;


public:

    //- Runtime type information
    ClassName("hemoglobinKinetics");


    // Constructors

        //- Construct from the coefficient dictionary; fixedO2 holds O2
        hemoglobinKinetics(const dictionary& dict, const bool fixedO2 = false);


    //- Destructor
    virtual ~hemoglobinKinetics() = default;


    // Member Functions

        // Coefficients

            const wordList& species() const
            {
                return species_;
            }

            label nSpecies() const
            {
                return species_.size();
            }

            label nReactions() const
            {
                return k_.size();
            }

            label o2Index() const
            {
                return o2Index_;
            }

            const scalarList& rateConstants() const
            {
                return k_;
            }

            scalar o2Solubility() const
            {
                return o2Solubility_;
            }

            scalar sitesPerTetramer() const
            {
                return sitesPerTetramer_;
            }

            bool fixedO2() const
            {
                return fixedO2_;
            }

            //- Hold dissolved O2 fixed (true) or let reactions change it
            void setFixedO2(const bool fixed)
            {
                fixedO2_ = fixed;
            }


        // Observables of a state c [mol/m^3]

            //- Oxygen saturation: bound O2 / O2 sites
            scalar saturation(const scalarField& c) const;

            //- Tetramer concentration [mol/m^3]
            scalar totalTetramer(const scalarField& c) const;

            //- Heme (= O2 site) concentration [mol/m^3]
            scalar totalHeme(const scalarField& c) const
            {
                return sitesPerTetramer_*totalTetramer(c);
            }

            //- Free + bound O2 [mol/m^3]
            scalar totalO2(const scalarField& c) const;

            //- Partial pressure of the dissolved O2 [Pa]
            scalar pO2(const scalarField& c) const
            {
                return c[o2Index_]/o2Solubility_;
            }

            //- Dissolved O2 concentration at partial pressure p [mol/m^3]
            scalar o2Concentration(const scalar p) const
            {
                return o2Solubility_*p;
            }

            //- State with dissolved O2 at PO2 = p [Pa] and `tetramer`
            //  mol/m^3 of hemoglobin in equilibrium with it: the null vector
            //  of the fixed-O2 network, found from the rate constants alone
            //  (neither MWC nor detailed balance is assumed)
            tmp<scalarField> equilibrium
            (
                const scalar p,
                const scalar tetramer
            ) const;


        // ODESystem

            //- Number of equations: one per species
            virtual label nEqns() const
            {
                return species_.size();
            }

            //- Mass-action right-hand side dc/dt
            virtual void derivatives
            (
                const scalar t,
                const scalarField& c,
                scalarField& dcdt
            ) const;

            //- Analytic Jacobian dfdc = d(dc/dt)/dc.  dfdt is the explicit
            //  time derivative the Rosenbrock methods add (k1 = f + dt d1
            //  dfdt): the system is autonomous, so it is zero, not dc/dt.
            virtual void jacobian
            (
                const scalar t,
                const scalarField& c,
                scalarField& dfdt,
                scalarSquareMatrix& dfdc
            ) const;


        // Integration

            //- True if every net rate is at round-off level: the state is
            //  in equilibrium to machine precision and no step can change
            //  it (dissolved O2 is not looked at when it is held fixed)
            bool stationary(const scalarField& c) const;

            //- Advance one cell's state c over dt with solver (which must
            //  have been built on this object).  dtTry is that cell's
            //  sub-step estimate: pass the previous call's value back in, as
            //  OpenFOAM's chemistry models do with deltaTChem.  A stationary
            //  cell is returned unchanged without calling the solver.
            void solve
            (
                scalarField& c,
                const scalar dt,
                const ODESolver& solver,
                scalar& dtTry
            ) const;


        // Work counters

            label nDerivatives() const
            {
                return nDerivatives_;
            }

            label nJacobians() const
            {
                return nJacobians_;
            }

            //- solve() calls that found the cell stationary and returned
            label nStationary() const
            {
                return nStationary_;
            }

            void resetCounters() const
            {
                nDerivatives_ = 0;
                nJacobians_ = 0;
                nStationary_ = 0;
            }
};


// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

} // End namespace Foam

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

#endif

// ************************************************************************* //
