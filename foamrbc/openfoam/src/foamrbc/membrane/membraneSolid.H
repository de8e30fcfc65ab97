/*---------------------------------------------------------------------------*\
Class
    Foam::membraneSolid

Description
    The membrane solids of the red cells: zones membrane_k (and the cytosol
    zones cytosol_k they enclose), their reference configuration and the
    elastic extra stress from the hyperelastic law.

    The membrane cells move with the material, so a membrane point's current
    position x and its reference position X give the deformation. Per cell,
    F = dx/dX is the least-squares fit over the cell's points; on the wedge
    this fit contains the hoop stretch r/R exactly, since the wedge points sit
    at +-alpha/2 around the axis in both configurations.

    The reference configuration is constant/pointReference (all mesh points;
    only membrane points are used). Without that file it is the initial mesh,
    i.e. the cell starts unstressed. A pre-stressed start writes a
    pointReference whose membrane points differ from the mesh.

    The law's optional area term needs the membrane's normal in the
    reference configuration; each membrane cell takes that of the nearest
    face of the cell's outer surface there (the layer is 3-5 cells thick, so
    the nearest outer face lies straight across it).
\*---------------------------------------------------------------------------*/

#ifndef foamrbc_membraneSolid_H
#define foamrbc_membraneSolid_H

#include "fvMesh.H"
#include "volFields.H"
#include "pointFields.H"
#include "mechanicalLaw.H"
#include "bitSet.H"

namespace Foam
{

class membraneSolid
{
    const fvMesh& mesh_;

    IOdictionary dict_;

    autoPtr<mechanicalLaw> law_;

    //- Cells of membrane_k and cytosol_k for each red cell k
    List<labelList> membraneCells_;
    List<labelList> cytosolCells_;

    //- Any membrane cell / point
    bitSet isMembraneCell_;
    bitSet isMembranePoint_;

    //- Faces between membrane_k and plasma (the cell's outer surface)
    List<labelList> outerFaces_;

    //- Points of membrane_k and cytosol_k
    List<labelList> redCellPoints_;

    //- Reference positions of all points (used at membrane points)
    pointField referencePoints_;

    //- Reference unit normal of the membrane at each membrane cell (zero
    //  elsewhere; only with the law's area term): that of the nearest outer
    //  face in the reference configuration
    vectorField referenceNormals_;

    void findZones();

    void findReferenceNormals();

public:

    membraneSolid(const fvMesh& mesh);

    //- The initial mesh (constant/polyMesh/points), whatever time the run
    //  starts from
    static tmp<pointField> initialPoints(const fvMesh& mesh);

    label nRedCells() const { return membraneCells_.size(); }
    const mechanicalLaw& law() const { return law_(); }
    const dictionary& dict() const { return dict_; }
    const labelList& membraneCells(label k) const { return membraneCells_[k]; }
    const labelList& cytosolCells(label k) const { return cytosolCells_[k]; }
    const labelList& outerFaces(label k) const { return outerFaces_[k]; }
    const labelList& redCellPoints(label k) const { return redCellPoints_[k]; }
    const bitSet& isMembraneCell() const { return isMembraneCell_; }
    const bitSet& isMembranePoint() const { return isMembranePoint_; }
    const pointField& referencePoints() const { return referencePoints_; }
    const vectorField& referenceNormals() const { return referenceNormals_; }

    //- Least-squares deformation gradient of a membrane cell for the
    //  point positions x
    tensor deformationGradient(label celli, const pointField& x) const;

    //- Deformation gradient of every membrane cell (identity elsewhere) for
    //  the point positions x
    tmp<tensorField> deformationGradients(const pointField& x) const;

    //- Stress after a step dt of the velocity gradient gradU from the
    //  deformation Fn: F = (I + dt L) Fn with L = grad(U)^T. Evaluating the
    //  provisional stress from the same cell gradient that the implicit
    //  elastic viscosity acts on keeps the outer iterations contracting;
    //  point-interpolated velocities do not (they see membrane modes the
    //  cell Laplacian does not damp). Returns the number of folded cells.
    label stress
    (
        const tensorField& Fn,
        const volTensorField& gradU,
        scalar dt,
        volSymmTensorField& tau,
        volScalarField& secantModulus
    ) const;

    //- Write the reference configuration (with the mesh, for restarts)
    void write() const;
};

} // End namespace Foam

#endif
