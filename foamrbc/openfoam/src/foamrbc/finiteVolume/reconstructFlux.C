#include "reconstructFlux.H"
#include "extrapolatedCalculatedFvPatchFields.H"

Foam::tmp<Foam::volVectorField> Foam::reconstructFlux(const surfaceScalarField& phi)
{
    const fvMesh& mesh = phi.mesh();
    const surfaceVectorField& Sf = mesh.Sf();
    const surfaceScalarField& magSf = mesh.magSf();

    tensorField M(mesh.nCells(), Zero);
    vectorField b(mesh.nCells(), Zero);

    const labelUList& own = mesh.owner();
    const labelUList& nei = mesh.neighbour();
    forAll(own, facei)
    {
        const vector n(Sf[facei]/magSf[facei]);
        const tensor SS(n*Sf[facei]);
        M[own[facei]] += SS;
        M[nei[facei]] += SS;
        b[own[facei]] += n*phi[facei];
        b[nei[facei]] += n*phi[facei];
    }
    forAll(mesh.boundary(), patchi)
    {
        const labelUList& fc = mesh.boundary()[patchi].faceCells();
        const vectorField& pSf = Sf.boundaryField()[patchi];
        const scalarField& pMagSf = magSf.boundaryField()[patchi];
        const scalarField& pPhi = phi.boundaryField()[patchi];
        forAll(fc, i)
        {
            const vector n(pSf[i]/pMagSf[i]);
            M[fc[i]] += n*pSf[i];
            b[fc[i]] += n*pPhi[i];
        }
    }

    tmp<volVectorField> tresult
    (
        new volVectorField
        (
            IOobject("reconstruct(" + phi.name() + ')', mesh.time().timeName(), mesh),
            mesh,
            dimensioned<vector>("0", phi.dimensions()/dimArea, Zero),
            extrapolatedCalculatedFvPatchField<vector>::typeName
        )
    );
    volVectorField& result = tresult.ref();
    forAll(M, celli)
    {
        result[celli] = inv(M[celli]) & b[celli];
    }
    result.correctBoundaryConditions();
    return tresult;
}
