/*---------------------------------------------------------------------------*\
Class
    Foam::membraneLayer

Description
    The ring of fluid cells around each membrane band (plasma outside,
    cytosol inside) moved with the membrane as if extruded from it: every
    fluid point of a cell that touches the band keeps, in meridian
    coordinates, its reference offset (along and across) from its foot on the
    nearest band surface segment, in that segment's current frame; the foot
    stays at the same fraction of the segment. The ring's cells then turn and
    stretch with the membrane instead of being sheared by a smoothing that
    averages displacements: on a sheared ring the pressure's non-orthogonal
    correction biases the settled shape (docs/decisions/mesh-motion.md).

    Optional, in constant/membraneProperties:
        meshMotion
        {
            attachedLayer       yes;    // default no (mesh.attached_layer)
            attachedLayerSides  both;   // or plasma, cytosol: the ring's sides
        }
    The ring's cells are then held in the smoothing like the membrane's.
    The settled shape's bias is the cytosol side's (measured with
    attachedLayerSides). Serial runs only: a segment's frame needs both of
    its points.
\*---------------------------------------------------------------------------*/

#ifndef foamrbc_membraneLayer_H
#define foamrbc_membraneLayer_H

#include "fvMesh.H"
#include "bitSet.H"
#include "vector2DField.H"
#include "membraneSolid.H"
#include "DynamicList.H"

namespace Foam
{

class membraneLayer
{
    //- The ring's fluid points and its cells (those whose every point is a
    //  membrane or a ring point)
    labelList points_;
    labelList cells_;
    bitSet isLayerPoint_;

    //- Each ring point's band segment (two membrane points), its foot's
    //  fraction along it and its offset (along, across) from the foot on
    //  the reference mesh
    labelList segmentA_, segmentB_;
    scalarField fraction_;
    List<vector2D> offset_;

public:

    //- The ring around every band of the mesh, from the reference points,
    //  on the plasma's side, the cytosol's or both; excluded points (wall,
    //  ends, fixed patches) are not moved by it
    membraneLayer
    (
        const fvMesh& mesh,
        const membraneSolid& solid,
        const pointField& points0,
        const bitSet& excluded,
        const bool plasma = true,
        const bool cytosol = true
    );

    const labelList& points() const { return points_; }
    const labelList& cells() const { return cells_; }
    bool isLayerPoint(label pointi) const { return isLayerPoint_.test(pointi); }

    //- The bands' surface segments on the reference points: the meridian
    //  edge (two points) of each internal face between a membrane cell and
    //  a fluid cell, with the fluid cell's zone (zone[cell]: -1 the plasma,
    //  k the cytosol of red cell k)
    static void bandSegments
    (
        const fvMesh& mesh,
        const membraneSolid& solid,
        const pointField& points0,
        const labelList& zone,
        DynamicList<label>& segA,
        DynamicList<label>& segB,
        DynamicList<label>& segZone
    );

    //- Unit normal of a meridian segment's unit tangent, turned +90 degrees
    static vector2D across(const vector2D& t)
    {
        return vector2D(-t.y(), t.x());
    }

    //- Meridian positions (x, r) of the ring points, in the order of
    //  points(), for the given membrane point positions
    List<vector2D> positions(const pointField& membranePositions) const;
};

} // End namespace Foam

#endif
