/*---------------------------------------------------------------------------*\
Class
    Foam::cytosolFrames

Description
    Places every cytosol point of a red cell from its membrane's inner
    surface alone: each point is carried by the current frame of every inner
    surface segment (its foot's fraction along the segment and its reference
    offset along and across it, as membraneLayer carries its ring), and the
    carried positions are averaged with weights L_s/(d_s + h/2)^2, L_s a
    segment's reference length, d_s the point's reference distance to it, h
    the shortest segment. The placement turns with the surface where it
    bends (the Laplacian of a displacement does not: a turned rim shears it)
    and has no memory: the same membrane gives the same cytosol, so the
    cytosol does not wear from step to step. At the 14 states where
    bottleneck-camera remeshed on the smoothing's cytosol (70-73.5 deg), the
    placement's worst cytosol face was 51-61 deg at the throat and its exit
    (docs/decisions/mesh-motion.md). Axis points are put back on the axis
    by the caller, as the attached ring's.

    Optional, in constant/membraneProperties (mesh.cytosol_placement):
        meshMotion { cytosolPlacement frames; }     // default smoothing
    The cytosol's cells are then held in the smoothing like the membrane's.
    Serial runs only: a segment's frame needs both of its points.
\*---------------------------------------------------------------------------*/

#ifndef foamrbc_cytosolFrames_H
#define foamrbc_cytosolFrames_H

#include "fvMesh.H"
#include "bitSet.H"
#include "vector2DField.H"
#include "membraneSolid.H"

namespace Foam
{

class cytosolFrames
{
    //- The placed points, whether a point is one, and its cells (those of
    //  the cytosols)
    labelList points_;
    bitSet isPlaced_;
    labelList cells_;

    //- Per placed point: the range of its (point, segment) entries in the
    //  flat lists below, and its red cell's first inner surface segment
    labelList first_, count_, segmentFirst_;

    //- The inner surface segments (two membrane points each), per red cell
    //  one after the other
    labelList segmentA_, segmentB_;

    //- Per (point, segment of its cell): the foot's fraction along the
    //  segment, the reference offset (along, across) and the normalised
    //  weight
    scalarField fraction_;
    List<vector2D> offset_;
    scalarField weight_;

public:

    //- The cytosol points of every red cell of the mesh, from the reference
    //  points; excluded points (wall, ends, fixed patches) are not placed
    cytosolFrames
    (
        const fvMesh& mesh,
        const membraneSolid& solid,
        const pointField& points0,
        const bitSet& excluded
    );

    const labelList& points() const { return points_; }
    const labelList& cells() const { return cells_; }
    bool isPlaced(label pointi) const { return isPlaced_.test(pointi); }

    //- Meridian positions (x, r) of the placed points, in the order of
    //  points(), for the given membrane point positions (axis points' r
    //  as the frames carry them)
    List<vector2D> positions(const pointField& membranePositions) const;
};

} // End namespace Foam

#endif
