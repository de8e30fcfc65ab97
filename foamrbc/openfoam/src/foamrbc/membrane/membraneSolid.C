#include "membraneSolid.H"

Foam::tmp<Foam::pointField> Foam::membraneSolid::initialPoints(const fvMesh& mesh)
{
    const pointIOField points
    (
        IOobject
        (
            "points",
            mesh.time().constant(),
            polyMesh::meshSubDir,
            mesh,
            IOobject::MUST_READ,
            IOobject::NO_WRITE,
            false
        )
    );
    return tmp<pointField>(new pointField(points));
}


Foam::membraneSolid::membraneSolid(const fvMesh& mesh)
:
    mesh_(mesh),
    dict_
    (
        IOobject
        (
            "membraneProperties",
            mesh.time().constant(),
            mesh,
            IOobject::MUST_READ,
            IOobject::NO_WRITE
        )
    ),
    law_(mechanicalLaw::New(dict_.subDict("mechanicalLaw"))),
    isMembraneCell_(mesh.nCells()),
    isMembranePoint_(mesh.nPoints()),
    referencePoints_()
{
    findZones();

    // The reference configuration is stored with the case; without it the
    // initial mesh is the reference (not the current one: on a restart the
    // mesh has moved)
    IOobject refIO
    (
        "pointReference",
        mesh.time().constant(),
        mesh,
        IOobject::MUST_READ,
        IOobject::NO_WRITE,
        false
    );
    if (refIO.typeHeaderOk<pointIOField>(true))
    {
        referencePoints_ = pointIOField(refIO);
    }
    else
    {
        referencePoints_ = initialPoints(mesh);
        write();
    }
    if (referencePoints_.size() != mesh.nPoints())
    {
        FatalErrorInFunction
            << "constant/pointReference has " << referencePoints_.size()
            << " points, the mesh " << mesh.nPoints()
            << exit(FatalError);
    }
    findReferenceNormals();
}


void Foam::membraneSolid::findReferenceNormals()
{
    referenceNormals_.setSize(mesh_.nCells(), Zero);
    if (law_->areaModulus() <= 0)
    {
        return;
    }
    const faceList& faces = mesh_.faces();
    forAll(membraneCells_, k)
    {
        const labelList& outer = outerFaces_[k];
        if (outer.empty())
        {
            FatalErrorInFunction
                << "membrane_" << k << " has no face on the plasma: the area "
                << "term needs the cell's outer surface" << exit(FatalError);
        }
        pointField centres(outer.size());
        vectorField normals(outer.size());
        forAll(outer, i)
        {
            const face& f = faces[outer[i]];
            centres[i] = f.centre(referencePoints_);
            normals[i] = f.unitNormal(referencePoints_);
        }
        for (const label celli : membraneCells_[k])
        {
            const labelList& pts = mesh_.cellPoints()[celli];
            point X(Zero);
            for (const label p : pts) X += referencePoints_[p];
            X /= pts.size();
            label nearest = 0;
            scalar best = GREAT;
            forAll(centres, i)
            {
                const scalar d = magSqr(centres[i] - X);
                if (d < best)
                {
                    best = d;
                    nearest = i;
                }
            }
            referenceNormals_[celli] = normals[nearest];
        }
    }
}


void Foam::membraneSolid::findZones()
{
    const cellZoneMesh& zones = mesh_.cellZones();
    const label nRed = dict_.get<label>("nCells");
    if (nRed < 0)
    {
        FatalIOErrorInFunction(dict_)
            << "entry 'nCells' = " << nRed << " must be >= 0" << exit(FatalIOError);
    }
    membraneCells_.setSize(nRed);
    cytosolCells_.setSize(nRed);
    outerFaces_.setSize(nRed);
    redCellPoints_.setSize(nRed);

    const label plasmaZone = zones.findZoneID("plasma");
    if (plasmaZone < 0)
    {
        FatalErrorInFunction
            << "the mesh has no cellZone 'plasma'; zones: " << zones.names()
            << exit(FatalError);
    }
    labelList zoneOfCell(mesh_.nCells(), -1);
    forAll(zones, zonei)
    {
        for (const label celli : zones[zonei]) zoneOfCell[celli] = zonei;
    }

    for (label k = 0; k < nRed; ++k)
    {
        const word mName("membrane_" + Foam::name(k));
        const word cName("cytosol_" + Foam::name(k));
        const label mz = zones.findZoneID(mName);
        const label cz = zones.findZoneID(cName);
        if (mz < 0 || cz < 0)
        {
            FatalErrorInFunction
                << "membraneProperties says nCells " << nRed
                << " but the mesh has no cellZone '" << (mz < 0 ? mName : cName)
                << "'; zones: " << zones.names() << exit(FatalError);
        }
        membraneCells_[k] = zones[mz];
        cytosolCells_[k] = zones[cz];
        for (const label celli : zones[mz])
        {
            isMembraneCell_.set(celli);
            for (const label pointi : mesh_.cellPoints()[celli])
            {
                isMembranePoint_.set(pointi);
            }
        }

        DynamicList<label> outer;
        for (label facei = 0; facei < mesh_.nInternalFaces(); ++facei)
        {
            const label zo = zoneOfCell[mesh_.faceOwner()[facei]];
            const label zn = zoneOfCell[mesh_.faceNeighbour()[facei]];
            if ((zo == mz && zn == plasmaZone) || (zo == plasmaZone && zn == mz))
            {
                outer.append(facei);
            }
        }
        outerFaces_[k].transfer(outer);

        bitSet inCell(mesh_.nPoints());
        for (const label zonei : {mz, cz})
        {
            for (const label celli : zones[zonei])
            {
                inCell.set(mesh_.cellPoints()[celli]);
            }
        }
        redCellPoints_[k] = inCell.toc();
    }
}


Foam::tensor Foam::membraneSolid::deformationGradient
(
    label celli,
    const pointField& x
) const
{
    const labelList& pts = mesh_.cellPoints()[celli];
    vector xMean(Zero), XMean(Zero);
    for (const label p : pts)
    {
        xMean += x[p];
        XMean += referencePoints_[p];
    }
    xMean /= pts.size();
    XMean /= pts.size();

    tensor XX(Zero), xX(Zero);
    for (const label p : pts)
    {
        const vector dX(referencePoints_[p] - XMean);
        const vector dx(x[p] - xMean);
        XX += dX*dX;
        xX += dx*dX;
    }
    return xX & inv(XX);
}


Foam::tmp<Foam::tensorField> Foam::membraneSolid::deformationGradients
(
    const pointField& x
) const
{
    tmp<tensorField> tF(new tensorField(mesh_.nCells(), tensor::I));
    for (const label celli : isMembraneCell_)
    {
        tF.ref()[celli] = deformationGradient(celli, x);
    }
    return tF;
}


Foam::label Foam::membraneSolid::stress
(
    const tensorField& Fn,
    const volTensorField& gradU,
    scalar dt,
    volSymmTensorField& tau,
    volScalarField& secantModulus
) const
{
    tau.primitiveFieldRef() = Zero;
    secantModulus.primitiveFieldRef() = 0;
    label nInverted = 0;
    for (const label celli : isMembraneCell_)
    {
        const tensor F((tensor::I + dt*gradU[celli].T()) & Fn[celli]);
        if (det(F) < 0.2)
        {
            ++nInverted;
            continue;
        }
        tau[celli] = law_->stress(F, referenceNormals_[celli]);
        secantModulus[celli] = law_->secantModulus(F, referenceNormals_[celli]);
    }
    tau.correctBoundaryConditions();
    secantModulus.correctBoundaryConditions();
    return returnReduce(nInverted, sumOp<label>());
}


void Foam::membraneSolid::write() const
{
    pointIOField out
    (
        IOobject
        (
            "pointReference",
            mesh_.time().constant(),
            mesh_,
            IOobject::NO_READ,
            IOobject::NO_WRITE
        ),
        referencePoints_
    );
    out.write();
}
