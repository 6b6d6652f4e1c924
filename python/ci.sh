#!/usr/bin/env bash
# The Python package's CI: build it into a virtual environment (created once, then reused) with
# its Ray and test extras, and run its pytest suite against the built command line.
# Called by .ci/run after `cargo test --release`; runs from any directory.
#   STABLEGRASP_VENV  the virtual environment (default: target/py-venv)
#   PYTHON            the interpreter that creates it (default: python3)
set -euo pipefail
cd "$(dirname "$0")/.."
venv="${STABLEGRASP_VENV:-target/py-venv}"
if [ ! -x "$venv/bin/python" ]; then
  py="${PYTHON:-python3}"
  # The standard library's venv, or virtualenv where the distribution leaves out ensurepip.
  "$py" -m venv "$venv" || { "$py" -m pip install --quiet virtualenv && "$py" -m virtualenv "$venv"; }
  "$venv/bin/python" -m pip install --quiet --upgrade pip
fi
# A local directory is always rebuilt and reinstalled: the extension is this checkout's.
"$venv/bin/python" -m pip install --quiet "./python[ray,test]"
# Lint the bindings as the root crate is linted (.ci/run lints the default member only).
cargo clippy --quiet -p stablegrasp-python --all-targets -- -D warnings
# The tests compare with the command line's JSON (cargo test --release has built it already).
cargo build --release --quiet --bin stablegrasp
# From the repository root, so that python/stablegrasp (sources without the native module)
# does not shadow the installed package.
"$venv/bin/python" -m pytest -q -p no:cacheprovider python/tests
