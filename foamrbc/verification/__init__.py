"""Verification cases of rbcFoam: small cases with exact or independent answers.

Each module builds one kind of case (mesh, fields, reference configuration) and knows its exact
answer; the tests and the benchmark scripts run them.
"""

from foamrbc.verification import shell  # noqa: F401  (thick Yeoh shell inflation)
