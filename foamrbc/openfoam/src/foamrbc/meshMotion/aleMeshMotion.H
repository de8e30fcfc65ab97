/*---------------------------------------------------------------------------*\
Class
    Foam::aleMeshMotion

Description
    The seed's standard ALE (frame ale, the default): the lab frame. The
    mesh is the initial mesh plus the smoothed displacement (fluidMeshMotion)
    without a translation; wall points slide along the initial wall.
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

public:

    TypeName("ale");

    //- Construct; the lab frame reads nothing from cameraProperties
    aleMeshMotion(fvMesh& mesh, const membraneSolid& solid, const dictionary&)
    :
        fluidMeshMotion(mesh, solid, "cellDisplacement", "slip")
    {}
};

} // End namespace Foam

#endif
