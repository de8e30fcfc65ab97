/*---------------------------------------------------------------------------*\
Class
    Foam::cameraMeshMotion

Description
    The seed's camera: a mesh of a window of the capillary around the cells
    that travels with them and fits the local wall.

    The camera position is the mean axial coordinate of the membrane points
    (all points of the membrane cells, over all red cells),
        m_c = < x_p >_membrane,
    so m_c(t) - m_c(0) is the mean axial displacement of the membrane (the
    seed's formula) and the camera velocity is U_c = dm_c/dt (a difference
    over each step). The mesh is the reference mesh (constant/polyMesh)
    translated axially by
        s = m_c(current membrane) - m_c(reference membrane)
    plus a bearing xi solved on the reference mesh (total, not incremental):
      - membrane points: xi = material displacement - s e_x (their positions
        are the material's, exactly);
      - wall points keep their reference axial coordinate in the camera
        frame, x = x0 + s, and take the local capillary radius R(x) from the
        tabulated profile of constant/cameraProperties (exactly, to
        round-off, on R's piecewise-linear interpolation);
      - inlet/outlet points slide radially (xi.n = 0) and axis points along
        the axis.
    The fluid points in between follow by a Laplacian of xi with the same
    diffusivity as the standard ALE (1/d^2 from the membrane), assembled on
    the reference geometry with the reference membrane: the rigid
    translation never goes through the variable-diffusivity solve, and the
    mesh is a function of the membrane positions alone (no hysteresis, so
    a restart reproduces it).

    The fluid velocity stays the lab-frame velocity: rbcFoam is quasi-steady
    Stokes (no ddt, no convection), so the mesh velocity enters nowhere; the
    wall is at rest (no-slip u = 0) although its points slide in the camera
    frame, and the outlet carries Poiseuille flow for the flow rate Q in its
    current radius (capillaryPoiseuilleVelocity).

    The state of the camera is geometric (the membrane and reference points):
    nothing to store for a restart, and a remesh around the current membrane
    makes the new reference mesh, whose translation then starts from zero.

    constant/cameraProperties:
        frame       camera;         // or ale: the standard ALE mesh motion
        windowStart -3.2e-05;       // [m] lab x of the scene's initial inlet
        profile     ((x R) ...);    // [m] capillary radius R(x), x increasing
\*---------------------------------------------------------------------------*/

#ifndef foamrbc_cameraMeshMotion_H
#define foamrbc_cameraMeshMotion_H

#include "membraneMeshMotion.H"
#include "redCellMeasures.H"
#include "vector2DField.H"

namespace Foam
{

class cameraMeshMotion
:
    public membraneMeshMotion
{
    //- The capillary profile R(x) [m], x increasing
    scalarField profileX_, profileR_;

    //- Lab x of the scene's initial window inlet [m]
    scalar windowStart_;

    //- Camera position of the reference mesh
    scalar referencePosition_;

    //- The bearing xi on the cells of the reference mesh
    volVectorField bearing_;

    //- Wall patches (fixed-value bearing) and end patches (slip)
    labelList wallPatches_;

public:

    //- The mesh motion of a case: cameraMeshMotion when
    //  constant/cameraProperties says frame camera, else the standard ALE
    static autoPtr<membraneMeshMotion> New(fvMesh& mesh, const membraneSolid& solid);

    cameraMeshMotion
    (
        fvMesh& mesh,
        const membraneSolid& solid,
        const dictionary& cameraDict
    );

    virtual ~cameraMeshMotion() = default;

    //- Capillary radius at lab x (linear in the table, constant beyond it)
    scalar capillaryRadius(scalar x) const;

    //- Camera position m_c of the given points: mean x of the membrane points
    scalar position(const pointField& points) const;

    //- Axial translation of the window from the scene's initial one, for
    //  the given mesh points (inlet x - windowStart)
    scalar windowShift(const pointField& points) const;

    //- Axial extent of the capillary profile [m]
    scalar profileStart() const { return profileX_.first(); }
    scalar profileEnd() const { return profileX_.last(); }

    //- Fill the camera entries of a step's record: m_c, U_c over the step
    //  from pointsStart, and the window shift, for the current mesh
    void record(stepInfo& info, const pointField& pointsStart, scalar dt) const;

    //- New mesh points for the given membrane positions
    virtual tmp<pointField> newPoints(const pointField& membranePositions);
};

} // End namespace Foam

#endif
