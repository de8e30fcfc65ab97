"""Packages of foamrbc's wheel; the metadata is in pyproject.toml.

``cases/`` and ``templates/`` stay at the repository's top level and are shipped inside the
package as ``foamrbc.scenes`` and ``foamrbc.templates`` (read with importlib.resources, see
foamrbc/resources.py). The C++ sources under foamrbc/openfoam are package data: `foamrbc build`
compiles them on the user's machine.
"""

from setuptools import find_namespace_packages, setup

PACKAGES = find_namespace_packages(include=["foamrbc", "foamrbc.*"], exclude=["*.lnInclude*", "*.Make.linux64*"])

setup(
    packages=[*PACKAGES, "foamrbc.scenes", "foamrbc.templates"],
    package_dir={"foamrbc.scenes": "cases", "foamrbc.templates": "templates"},
    package_data={
        "": ["*.yaml", "*.csv", "*.C", "*.H", "files", "options"],
        "foamrbc.scenes": ["*.yaml", "*/*.yaml"],
        "foamrbc.templates": ["0/*", "constant/*", "system/*"],
    },
    include_package_data=False,
)
