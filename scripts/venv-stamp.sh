#!/usr/bin/env bash
# The fingerprint of what .venv was set up from (scripts/setup.sh writes
# it, scripts/test.sh compares it): python3's version and the Python
# requirements, with every file they include with `-r`.
set -euo pipefail
cd "$(dirname "$0")/../tests/python"
files=(requirements.txt)
while read -r included; do files+=("$included"); done \
    < <(sed -n 's/^-r[[:space:]]*//p' requirements.txt)
{ python3 --version; cat "${files[@]}"; } | sha256sum | cut -d' ' -f1
