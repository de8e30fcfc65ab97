#include "elasticForceFlux.H"
#include "fvc.H"
#include "surfaceInterpolationScheme.H"

Foam::elasticForceFlux::elasticForceFlux
(
    const fvMesh& mesh,
    const membraneSolid& solid
)
:
    mesh_(mesh),
    solid_(solid),
    depth_(mesh.nCells(), -1)
{
    // Breadth-first from each cytosol through its membrane: the hop count
    // is the layer index in the structured membrane band
    const labelListList& cellCells = mesh.cellCells();
    label deepest = 0;
    for (label k = 0; k < solid.nRedCells(); ++k)
    {
        bitSet inMembrane(mesh.nCells());
        inMembrane.set(solid.membraneCells(k));
        DynamicList<label> front(solid.cytosolCells(k));
        for (const label c : front) depth_[c] = 0;
        for (label layer = 1; front.size(); ++layer)
        {
            DynamicList<label> next;
            for (const label c : front)
            {
                for (const label nb : cellCells[c])
                {
                    if (inMembrane.test(nb) && depth_[nb] < 0)
                    {
                        depth_[nb] = layer;
                        next.append(nb);
                        deepest = max(deepest, layer);
                    }
                }
            }
            front.transfer(next);
        }
        for (const label c : solid.membraneCells(k))
        {
            if (depth_[c] < 0)
            {
                FatalErrorInFunction
                    << "membrane_" << k << " cell " << c
                    << " is not connected to cytosol_" << k
                    << " through membrane cells" << exit(FatalError);
            }
        }
    }
    for (scalar& d : depth_)
    {
        if (d < 0) d = deepest + 1;
    }
}


Foam::tmp<Foam::volVectorField> Foam::elasticForceFlux::membraneNormals() const
{
    volScalarField depth
    (
        IOobject("membraneDepth", mesh_.time().timeName(), mesh_),
        mesh_,
        dimensionedScalar(dimless, Zero),
        "zeroGradient"
    );
    depth.primitiveFieldRef() = depth_;
    depth.correctBoundaryConditions();

    const volVectorField gradDepth(fvc::grad(depth));
    tmp<volVectorField> tn
    (
        new volVectorField
        (
            IOobject("membraneNormal", mesh_.time().timeName(), mesh_),
            mesh_,
            dimensionedVector(dimless, Zero),
            "zeroGradient"
        )
    );
    volVectorField& n = tn.ref();
    for (const label c : solid_.isMembraneCell())
    {
        n[c] = gradDepth[c]/(mag(gradDepth[c]) + VSMALL);
    }
    n.correctBoundaryConditions();
    return tn;
}


Foam::tmp<Foam::surfaceScalarField> Foam::elasticForceFlux::flux
(
    const volSymmTensorField& tau
) const
{
    const volVectorField n(membraneNormals());
    const volScalarField q("tauNormal", n & tau & n);
    const volSymmTensorField tauRest("tauRest", tau - q*symmTensor::I);
    const volVectorField fRest(fvc::div(mesh_.Sf() & fvc::interpolate(tauRest)));

    return
        fvc::snGrad(q)*mesh_.magSf()
      + (
            surfaceInterpolationScheme<vector>::interpolate
            (
                fRest, 1.0 - mesh_.weights()
            )
          & mesh_.Sf()
        );
}
