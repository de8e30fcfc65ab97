"""Results and reports: ``CASE/results.h5`` (written as the run goes), derived quantities, plots, renders.

* :func:`load` reads a case's results.h5 into numpy arrays named with their units;
* :class:`~foamrbc.post.results.ResultsWriter` and
  :func:`~foamrbc.post.results.sync_from_steps_csv` write it (the run loop's side);
* :func:`~foamrbc.post.derived.derive` computes the quantities the report plots;
* :func:`~foamrbc.post.report.write_report` builds ``report/index.html``.

The file layout is documented in ``docs/reference/results-h5.md``.
"""

from .reader import ProfileSet, Results, load

__all__ = ["load", "Results", "ProfileSet"]
