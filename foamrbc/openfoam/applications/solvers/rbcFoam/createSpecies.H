// Dissolved O2 and hemoglobin (redCellSpecies), only if the case has a
// constant/speciesProperties that is active: otherwise nothing is created
autoPtr<redCellSpecies> species(redCellSpecies::New(mesh, solid));
if (species.valid())
{
    measures.addColumns(species->columnNames());
}
if (freezeSteadyFlow && (!camera || !species.valid()))
{
    FatalErrorInFunction
        << "RBC freezeSteadyFlow yes needs the camera frame and species (a frozen"
        << " step solves the species alone in the travelling window); this case has "
        << (camera ? "no species" : "the standard ALE frame")
        << ": set freezeSteadyFlow no" << exit(FatalError);
}
