// Dissolved O2 and hemoglobin (redCellSpecies), only if the case has a
// constant/speciesProperties that is active: otherwise nothing is created
autoPtr<redCellSpecies> species(redCellSpecies::New(mesh, solid));
if (species.valid())
{
    measures.addColumns(species->columnNames());
}
