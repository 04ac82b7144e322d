#!/usr/bin/env bash
# Create/update the Python environment of the project: .venv at the repository root with the
# pinned packages of requirements.txt and the hexapod_cosim package (editable, python/).
#
# Idempotent and quick when nothing changed: a stamp file (.venv/.bootstrap-stamp) holds a hash
# of requirements.txt and python/pyproject.toml; when it matches, nothing is installed.
# Usage: scripts/bootstrap.sh [--force]      (PYTHON=python3.11 scripts/bootstrap.sh to choose)
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
venv="$repo/.venv"
stamp="$venv/.bootstrap-stamp"
python="${PYTHON:-python3}"

hash="$(cat "$repo/requirements.txt" "$repo/python/pyproject.toml" | sha256sum | cut -d' ' -f1)"

if [[ "${1:-}" != "--force" && -x "$venv/bin/python" && -f "$stamp" && "$(cat "$stamp")" == "$hash" ]]; then
    echo "bootstrap: $venv is up to date"
    exit 0
fi

if [[ ! -x "$venv/bin/python" ]]; then
    echo "bootstrap: creating $venv"
    "$python" -m venv "$venv"
fi

"$venv/bin/python" -m pip install --quiet --disable-pip-version-check --upgrade pip
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check -r "$repo/requirements.txt"
# the build backend prints advice about editable installs on stderr: show it only on failure
if ! log="$("$venv/bin/python" -m pip install --quiet --disable-pip-version-check -e "$repo/python" 2>&1)"; then
    echo "$log" >&2
    exit 1
fi
"$venv/bin/python" -c "import fmpy, numpy, scipy, matplotlib, tqdm, can, cantools, canopen, distributed, rerun, mujoco, hexapod_cosim"

echo "$hash" > "$stamp"
echo "bootstrap: $venv ready ($("$venv/bin/python" --version))"
