/*---------------------------------------------------------------------------*\
Class
    Foam::membraneMeshMotion

Description
    Moves the mesh of the seed's standard ALE: membrane points follow the
    material, wall points slide along the (fixed) wall, inlet/outlet points
    slide radially, axis points slide along the axis, and the fluid points
    in between follow by a Laplacian smoothing of the total displacement
    from the initial mesh (no drift), with a diffusivity 1/d^2 in the
    distance d to the nearest membrane point so that cells near the cells
    move almost rigidly instead of folding.

    Everything is done in meridian coordinates (x, r): a point keeps its
    wedge angle, so the wedge stays planar whatever the displacement.

    The camera frame (cameraMeshMotion) derives from this class: its mesh is
    the reference mesh translated by the cells' mean axial displacement plus
    a bearing smoothed with the same diffusivity.

    Optional, in constant/membraneProperties:
        meshMotion { fixedPatches (inlet outlet); }
    pins the points of the named patches at their initial positions (the
    smoothing sees a zero displacement there) instead of letting them slide:
    for cases whose boundaries are not a capillary's, e.g. the spherical
    shell of the inflation test. Membrane points on such a patch still follow
    the material. Without the entry nothing is pinned. A mesh without wall
    faces is fine (there is no wall to slide along).
\*---------------------------------------------------------------------------*/

#ifndef foamrbc_membraneMeshMotion_H
#define foamrbc_membraneMeshMotion_H

#include "fvMesh.H"
#include "volFields.H"
#include "membraneSolid.H"

namespace Foam
{

class membraneMeshMotion
{
protected:

    fvMesh& mesh_;
    const membraneSolid& solid_;

    //- The initial mesh (constant/polyMesh/points)
    pointField points0_;

    //- Unit radial direction of every point in the y-z plane (0 on the axis)
    vectorField radialDir_;

    //- Point kinds
    bitSet onAxis_, onWall_, onEnds_;

    //- Patches whose points stay at their initial positions
    //  (membraneProperties meshMotion.fixedPatches), and their points
    labelList fixedPatches_;
    bitSet onFixed_;

    //- The wall as r(x), from the initial wall points (sorted by x)
    scalarField wallX_, wallR_;

    volVectorField cellDisplacement_;

    scalar wallRadius(scalar x) const;

    //- Piecewise-linear y(x) of a table sorted in x, constant beyond its ends
    static scalar interpolate(const scalarField& xs, const scalarField& ys, scalar x);

    //- Patch indices named by meshMotion.fixedPatches (empty without it)
    static labelList readFixedPatches(const fvMesh& mesh, const dictionary& dict);

    //- Smoothing diffusivity 1/(d^2 + h^2) on the mesh's current cell
    //  centres, d the distance to the nearest of the membrane points given
    tmp<volScalarField> smoothingDiffusivity(const pointField& membranePositions) const;

    //- The membrane cells and the displacement they are held at: the mean
    //  over each cell's points of (membrane position - initial point) - offset
    void heldMembraneCells
    (
        const pointField& membranePositions,
        const vector& offset,
        labelList& cells,
        vectorField& values
    ) const;

public:

    membraneMeshMotion(fvMesh& mesh, const membraneSolid& solid);

    virtual ~membraneMeshMotion() = default;

    //- Meridian coordinates (x, r) of a point
    static vector2D meridian(const point& p)
    {
        return vector2D(p.x(), Foam::sqrt(sqr(p.y()) + sqr(p.z())));
    }

    //- The point at meridian position (x, r) on point i's wedge plane
    point onWedge(label pointi, scalar x, scalar r) const
    {
        return point(x, 0, 0) + r*radialDir_[pointi];
    }

    //- Advance membrane points by dt*pointVelocity (meridian components),
    //  other points unchanged
    tmp<pointField> advanceMembrane
    (
        const pointField& x,
        const vectorField& pointVelocity,
        scalar dt
    ) const;

    //- Dilate the points of one red cell about its axial centroid xc by s
    //  in meridian coordinates (x - xc and r scale by s): restores the
    //  enclosed volume by s^3 without moving the cell or changing its shape
    void dilate(pointField& x, const labelList& cellPoints, scalar xc, scalar s) const;

    //- New mesh points for the given membrane point positions
    virtual tmp<pointField> newPoints(const pointField& membranePositions);

    //- The smoothed displacement field newPoints solves for. Its
    //  non-orthogonal correction is lagged (taken from the field's current
    //  values), so the fluid mesh of a step depends slightly on the field
    //  it starts from: a step that is retried restores it
    virtual volVectorField& smoothedDisplacement() { return cellDisplacement_; }
};

} // End namespace Foam

#endif
