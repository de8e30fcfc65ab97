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
    plus a bearing xi, a total displacement from the reference mesh (not
    incremental: no drift):
      - membrane points: xi = material displacement - s e_x (their positions
        are the material's, exactly);
      - wall points: xi.n fits the wall to the local capillary radius (the
        reference wall taken to R(x0 + s) at the same camera-frame x0) and
        the points slide along the wall with the smoothed axial bearing, as
        in the standard ALE, x = x0 + s + xi_x, r = R(x) from the tabulated
        profile of constant/cameraProperties (exactly, to round-off, on its
        piecewise-linear interpolation). Keeping x0 + s instead shears the
        thin rim-wall gap as the parachute's rim falls behind the mean
        (docs/decisions/solver-history.md); corner points (wall and ends) stay at x0 + s;
      - inlet/outlet points slide radially (xi.n = 0) and axis points along
        the axis.
    The fluid points in between follow by a Laplacian of xi with the same
    diffusivity as the standard ALE (1/d0^2 from the membrane on the
    reference mesh). The rigid
    translation never goes through this variable-diffusivity solve. Like the
    standard ALE's, the operator is assembled on the current mesh; assembled
    on the reference mesh instead (which makes the mesh a function of the
    membrane alone) the cytosol's non-orthogonality rose faster
    (docs/decisions/solver-history.md).

    The fluid velocity stays the lab-frame velocity: rbcFoam is quasi-steady
    Stokes (no ddt, no convection), so the mesh velocity enters nowhere; the
    wall is at rest (no-slip u = 0) although its points slide in the camera
    frame, and the outlet carries Poiseuille flow for the flow rate Q in its
    current radius (capillaryPoiseuilleVelocity).

    The state of the camera is geometric (the membrane and reference points,
    and the mesh written with each time): nothing else to store for a
    restart, and a remesh around the current membrane makes the new
    reference mesh, whose translation then starts from zero.

    constant/cameraProperties:
        frame       camera;         // or ale: the standard ALE mesh motion
        windowStart -3.2e-05;       // [m] lab x of the scene's initial inlet
        capillaryEnd 3e-04;         // [m] stop when the window's outlet reaches it
                                    //     (optional; default: never)
        profile     ((x R) ...);    // [m] capillary radius R(x), x increasing
\*---------------------------------------------------------------------------*/

#ifndef foamrbc_cameraMeshMotion_H
#define foamrbc_cameraMeshMotion_H

#include "fluidMeshMotion.H"
#include "vector2DField.H"

namespace Foam
{

class cameraMeshMotion
:
    public fluidMeshMotion
{
    //- The capillary profile R(x) [m], x increasing
    scalarField profileX_, profileR_;

    //- Lab x of the scene's initial window inlet [m]
    scalar windowStart_;

    //- Lab x of the simulated capillary's end: the run is over when the
    //  window's outlet reaches it (the cells have seen the whole profile)
    scalar capillaryEnd_;

    //- Camera position of the reference mesh
    scalar referencePosition_;

protected:

    //- s: the membrane's mean axial displacement from the reference mesh
    virtual scalar translation(const pointField& membranePositions) const;

    //- The capillary's radius
    virtual scalar wallRadius(scalar x) const
    {
        return capillaryRadius(x);
    }

    //- The bearing's normal value on the wall: the reference wall taken to
    //  the capillary radius at the translated position
    virtual void setWallDisplacement(scalar s);

public:

    TypeName("camera");

    //- Construct from constant/cameraProperties (the bearing xi is the
    //  base's smoothed displacement)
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

    //- Lab x of the window's outlet: the largest x of the given points
    scalar outletPosition(const pointField& points) const;

    //- Whether the window's outlet has reached the capillary's end
    virtual bool reachedEnd(const pointField& points) const;

    //- The capillary's end, for the run's status
    virtual string endReason() const;

    //- Largest relative change of the capillary radius over lab
    //  xStart <= x <= xEnd: (max R - min R)/max R on the profile table
    scalar wallRadiusVariation(scalar xStart, scalar xEnd) const;

    //- Lab x of the window's inlet for the given mesh points
    scalar inletPosition(const pointField& points) const
    {
        return windowStart_ + windowShift(points);
    }

    scalar capillaryEnd() const { return capillaryEnd_; }

    //- Axial extent of the capillary profile [m]
    scalar profileStart() const { return profileX_.first(); }
    scalar profileEnd() const { return profileX_.last(); }

    //- Fill the camera entries of a step's record: m_c, U_c over the step
    //  from pointsStart, the window shift, and how far the membrane's step
    //  was from a rigid translation, for the current mesh
    virtual void record(stepInfo& info, const pointField& pointsStart, scalar dt) const;
};

} // End namespace Foam

#endif
