#!/usr/bin/env bash
# Installs whatever is missing for this project, and nothing else. A second run with nothing
# missing takes about a second. Called by every Makefile target.
set -euo pipefail
cd "$(dirname "$0")/.."

DEBS=(python3-dolfinx python3-venv python3-scipy libglu1-mesa libxrender1 libxcursor1 libxft2
      libxinerama1 libgl1 libosmesa6 libxkbcommon0 openmpi-bin)
missing=()
for p in "${DEBS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing Debian packages: ${missing[*]}"
  SUDO=""
  if [ "$(id -u)" != 0 ]; then
    command -v sudo >/dev/null || { echo "setup: need root or sudo to install ${missing[*]}" >&2; exit 1; }
    SUDO=sudo
  fi
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}" >/dev/null
fi

# dolfinx and petsc4py live in Debian's /usr/bin/python3; the python3 on PATH may be another one.
if [ ! -x .venv/bin/python ]; then
  echo "setup: creating .venv from /usr/bin/python3 with system site packages"
  /usr/bin/python3 -m venv --system-site-packages .venv
fi

stamp=.venv/.fdem-installed
if [ ! -f "$stamp" ] || [ pyproject.toml -nt "$stamp" ] || [ constraints.txt -nt "$stamp" ]; then
  echo "setup: pip-installing the project and its dependencies (numpy<2 kept by constraints.txt)"
  .venv/bin/python -m pip install -q --upgrade pip >/dev/null 2>&1 || true
  # the distribution was called fdem-hf before; two names for one source tree would confuse pip
  .venv/bin/python -m pip uninstall -y -q fdem-hf >/dev/null 2>&1 || true
  # pip's build backend prints notices about editable installs that are not ours to act on: keep its log, show it
  # only when the install fails
  if ! .venv/bin/python -m pip install -q -c constraints.txt -e ".[dev]" > .venv/pip-install.log 2>&1; then
    cat .venv/pip-install.log >&2
    echo "setup: pip install failed (log above, also in .venv/pip-install.log)" >&2
    exit 1
  fi
  touch "$stamp"
fi
.venv/bin/python -c "import fdem._env as e; e.check_environment(verbose=False)"
