/*---------------------------------------------------------------------------*\
Class
    Foam::aleMeshMotion

Description
    The seed's standard ALE (frame ale, the default): the lab frame. The
    mesh is the initial mesh plus the smoothed displacement (fluidMeshMotion)
    without a translation; wall points slide along the initial wall, and the
    wall's radial displacement is the change of radius along that slide, so
    the fluid next to a wall point that slides into a narrowing moves in
    with it (with a zero radial displacement there, slip, the first layer
    of cells was left outside the narrowed wall and folded at the
    bottleneck's throat, docs/decisions/mesh-motion.md). The wall condition
    is directionMixed: the radial component fixed, the axial one free. A
    normal-slip condition would let the tangent of a sloped wall carry the
    large axial displacement of the lab frame into the radial one (slope x
    tens of um), squeezing the fluid inside the narrowing's wall.
\*---------------------------------------------------------------------------*/

#ifndef foamrbc_aleMeshMotion_H
#define foamrbc_aleMeshMotion_H

#include "fluidMeshMotion.H"

namespace Foam
{

class aleMeshMotion
:
    public fluidMeshMotion
{
protected:

    virtual scalar translation(const pointField&) const
    {
        return 0;
    }

    virtual scalar wallRadius(scalar x) const
    {
        return initialWallRadius(x);
    }

    //- Wall faces: the radial component R0(x0 + dx) - R0(x0), dx the face's
    //  present axial displacement (the last iterate's); the axial component
    //  free (zero gradient)
    virtual void setWallDisplacement(scalar s);

public:

    TypeName("ale");

    //- Construct; the lab frame reads nothing from cameraProperties
    aleMeshMotion(fvMesh& mesh, const membraneSolid& solid, const dictionary&)
    :
        fluidMeshMotion(mesh, solid, "cellDisplacement", "directionMixed")
    {}
};

} // End namespace Foam

#endif
