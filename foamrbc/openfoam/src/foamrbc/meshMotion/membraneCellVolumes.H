/*---------------------------------------------------------------------------*\
Class
    Foam::membraneCellVolumes

Description
    Keeps the volume of every membrane cell at its value on the initial mesh
    (constant/polyMesh/points): the membrane is incompressible, and its cells
    are material.

    Why: the membrane points move with velocities interpolated from cell
    centres, which are not the divergence-free face fluxes; in the 67 nm
    membrane cells, where the elastic force and the pressure jump, the two
    differ most. Without a constraint the rim of a parachute lost most of its
    membrane cell volume and the run stopped on a folded cell
    (docs/decisions/solver-history.md); the isochoric elastic law does not resist it, nor can any isotropic
    stress (the pressure absorbs it).

    How: after the points have moved, project them onto the constraints
    V_c(x) = V_c0 by Kaczmarz sweeps, c over the membrane cells: each sweep
    moves the meridian points of one cell along the gradient of its volume,
    x <- x - (V_c - V_c0) g/|g|^2. On the wedge a cell's volume is
    proportional to the first moment int r dA of its meridian polygon (the
    cell's front wedge face), so the constraint is two-dimensional; points on
    the back wedge plane follow their front twins, axis points keep r = 0.
    The move is the smallest that restores the volumes: it is mostly across
    the membrane (the gradient of a thin cell's volume is normal to its long
    faces), i.e. it restores the thickness.
\*---------------------------------------------------------------------------*/

#ifndef foamrbc_membraneCellVolumes_H
#define foamrbc_membraneCellVolumes_H

#include "fvMesh.H"
#include "membraneSolid.H"

namespace Foam
{

class fluidMeshMotion;

class membraneCellVolumes
{
    const fvMesh& mesh_;

    //- Ordered points of each membrane cell's front wedge face
    List<labelList> polygons_;

    //- The membrane cell of each polygon
    labelList cells_;

    //- Front point of every point (itself on the front plane and the axis)
    labelList frontTwin_;

    //- int r dA of each polygon on the initial mesh
    scalarField moment0_;

public:

    //- int r dA of the polygon poly of meridian positions m (positive when
    //  counter-clockwise in (x, r)); a wedge cell's volume is sin(theta) times it
    static scalar moment(const labelList& poly, const UList<vector2D>& m);

    //- Gradient of int r dA with respect to the vertex self of a polygon,
    //  between its neighbours prev and next
    static vector2D momentGradient
    (
        const vector2D& prev,
        const vector2D& self,
        const vector2D& next
    );

    membraneCellVolumes
    (
        const fvMesh& mesh,
        const membraneSolid& solid,
        const pointField& initialPoints
    );

    const fvMesh& mesh() const { return mesh_; }

    //- Ordered points of each membrane cell's front wedge face
    const List<labelList>& polygons() const { return polygons_; }

    //- The membrane cell of each polygon
    const labelList& cells() const { return cells_; }

    //- int r dA of each polygon on the initial mesh
    const scalarField& initialMoments() const { return moment0_; }

    //- Put every back-plane point at its front twin's meridian position
    void alignTwins(pointField& x, const fluidMeshMotion& motion) const;

    //- Project the points x onto the membrane cell volume constraints;
    //  returns the largest relative volume error before the projection
    scalar apply(pointField& x, const fluidMeshMotion& motion) const;
};

} // End namespace Foam

#endif
