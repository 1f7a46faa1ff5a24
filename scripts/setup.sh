#!/usr/bin/env bash
# The set-up the test command needs beyond Rust: the Python venv .venv with
# fmpy, pytest and the examples' packages from PyPI
# (tests/python/requirements.txt). Run it once, and again when the
# requirements change (scripts/test.sh says so). The cross toolchains are
# set up apart, as root: scripts/cross/install-toolchains.sh.
set -euo pipefail
cd "$(dirname "$0")/.."

if ! python3 -c 'import venv, ensurepip' >/dev/null 2>&1; then
    echo "python3 has no venv/ensurepip: install python3-venv (Debian, Ubuntu), then again" >&2
    exit 1
fi
[ -x .venv/bin/python ] || python3 -m venv .venv
.venv/bin/python -m pip install --quiet --disable-pip-version-check -r tests/python/requirements.txt
bash scripts/venv-stamp.sh > .venv/requirements.stamp
echo "set up .venv ($(.venv/bin/python --version), fmpy $(.venv/bin/python -c 'import fmpy; print(fmpy.__version__)'))"
