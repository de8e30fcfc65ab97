// Species for the step just converged, on the moved mesh (operator split:
// transport, then reactions; see redCellSpecies.H). The two frame-dependent
// inputs are named here:
//  - the flux that convects the species: the material's volume flux through
//    the moving faces, phi minus the volume the faces swept this step; in the
//    camera frame the swept volume includes the window's translation, so this
//    is the flux relative to the camera as well;
//  - the wall's lab-frame offset: the wall at mesh position x is at lab
//    position x + offset when its permeability is decided. The camera mesh is
//    the reference mesh translated by the camera shift, so its coordinates are
//    lab coordinates already: 0 in both frames.
if (species.valid())
{
    const surfaceScalarField phiConvect("phiConvect", phi - species->meshFlux());
    const scalar wallLabOffset = 0;
    species->solve(phiConvect, wallLabOffset);
    info.extraColumns = species->columnValues();
}
