#!/usr/bin/env bash
# foamrbc set-up: OpenFOAM (Debian's package), a Python virtual environment in .venv,
# foamrbc's compiled OpenFOAM code; then either the default scene end to end or the tests.
#
#   bash setup.sh            install, then make, run and report the default scene (runs/parachute:
#                            a seed cell carried into its parachute shape, about two minutes)
#   bash setup.sh --test     install, then run the test suite (what CI runs)
#   bash setup.sh --no-run   install only
#
# Idempotent: a second run checks what is there and does nothing slow.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")"

mode=run
case "${1:-}" in
  "") ;;
  --test) mode=test; shift ;;
  --no-run) mode=none; shift ;;
  -h|--help) sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
  *) echo "setup.sh: unknown option '$1' (try --help)" >&2; exit 2 ;;
esac

DEFAULT_SCENE=parachute
# OpenFOAM itself; the libraries gmsh's and VTK's wheels load; tar/bzip2 for the source headers
APT_PACKAGES="openfoam libopenfoam dpkg-dev bzip2 libgl1 libglu1-mesa libxrender1 libxcursor1 libxft2 libxinerama1 libosmesa6"

step() { printf '\n== %s\n' "$*"; }
started=$(date +%s)

step "system packages"
missing=""
for p in $APT_PACKAGES; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
if [ -n "$missing" ]; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "Missing Debian packages:$missing"
    echo "Run this once with sudo, then run setup.sh again:"
    echo "    sudo apt-get update && sudo apt-get install -y $missing"
    exit 1
  fi
  echo "installing:$missing"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $missing >/dev/null
else
  echo "all present"
fi

step "Python environment (.venv)"
PYTHON=${PYTHON:-python3}
"$PYTHON" -c 'import sys; sys.exit(sys.version_info < (3, 11))' || {
  echo "foamrbc needs Python >= 3.11; found $("$PYTHON" --version 2>&1). Set PYTHON=/path/to/python3.11" >&2; exit 1; }
[ -x .venv/bin/python ] || "$PYTHON" -m venv .venv
deps_hash=$(sha256sum pyproject.toml | cut -c1-16)
if [ "$(cat .venv/.foamrbc-deps 2>/dev/null || true)" != "$deps_hash" ]; then
  .venv/bin/python -m pip install -q --upgrade pip
  .venv/bin/python -m pip install -q -e '.[test]'
  echo "$deps_hash" > .venv/.foamrbc-deps
else
  echo "up to date"
fi

step "foamrbc's OpenFOAM code (foamrbc build)"
.venv/bin/foamrbc build

echo "set-up took $(( $(date +%s) - started )) s"

case "$mode" in
  test)
    step "tests"
    exec .venv/bin/python -m pytest -q -p no:cacheprovider
    ;;
  run)
    step "default scene: $DEFAULT_SCENE"
    .venv/bin/foamrbc make-case "$DEFAULT_SCENE" -o "runs/$DEFAULT_SCENE" --force
    .venv/bin/foamrbc run "runs/$DEFAULT_SCENE"
    .venv/bin/foamrbc report "runs/$DEFAULT_SCENE"
    ;;
esac
