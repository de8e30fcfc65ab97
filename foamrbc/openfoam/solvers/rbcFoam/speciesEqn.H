// Species for the step just converged, on the moved mesh (operator split:
// transport, then reactions; see redCellSpecies.H). The two frame-dependent
// inputs are named here:
//  - the flux that convects the species: the material's volume flux through
//    the moving faces, phi minus the volume the faces swept this step (lab
//    frame, standard ALE);
//  - the wall's lab-frame offset: the wall at mesh position x is at lab
//    position x + offset when its permeability is decided (lab frame: 0).
if (species.valid())
{
    const surfaceScalarField phiConvect("phiConvect", phi - species->meshFlux());
    const scalar wallLabOffset = 0;
    species->solve(phiConvect, wallLabOffset);
    info.extraColumns = species->columnValues();
}
