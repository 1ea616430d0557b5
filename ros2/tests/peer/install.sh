#!/usr/bin/env bash
# Installs the second DDS implementation the interoperability test talks to: Eclipse Cyclone
# DDS through its Python binding, pinned, in a virtual environment under target/ (the test
# looks there, or at $ARGUS_CYCLONE_PYTHON). Needs python3 with venv and the package index.
set -euo pipefail
cd "$(dirname "$0")/../../.."
venv=target/cyclone-venv
if [ -x "$venv/bin/python" ] && "$venv/bin/python" -c "import cyclonedds" 2>/dev/null; then
    exit 0
fi
python3 -m venv "$venv"
"$venv/bin/pip" install --quiet --disable-pip-version-check cyclonedds==11.0.1
