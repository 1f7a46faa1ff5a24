#!/usr/bin/env bash
# The fingerprint of the Python requirements .venv was set up from
# (scripts/setup.sh writes it, scripts/test.sh compares it).
set -euo pipefail
cd "$(dirname "$0")/.."
cat tests/python/requirements.txt examples/hvac_damper/requirements.txt \
    examples/sweep_dask/requirements.txt | sha256sum | cut -d' ' -f1
