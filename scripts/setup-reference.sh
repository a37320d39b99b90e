#!/usr/bin/env bash
# Create (once) the Python venv holding the independent reference implementation
# (Pinocchio) used by tests/reference/ and scripts/bench-pinocchio.sh.
# Idempotent: a venv that already imports pinocchio and has the C++ headers is left alone.
# Prints the venv's python path on stdout (everything else goes to stderr).
set -euo pipefail

REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
VENV="${COJUMP_REF_VENV:-$REPO/.venv-ref}"
PY="$VENV/bin/python"
# Pinned so reference numbers don't drift under us. The pin wheel ships Pinocchio's
# C++ headers but not those of Eigen and urdfdom_headers (3.x, the version the wheel
# was built against); bench_pinocchio.cpp needs both, so they come from their cmeel wheels.
PKGS=(pin==4.1.0 numpy cmeel-eigen==3.4.1 cmeel-urdfdom-headers==3.0.0)

if [[ ! -x "$PY" ]]; then
  command -v python3 >/dev/null || { echo "setup-reference: python3 not found" >&2; exit 1; }
  echo "setup-reference: creating venv $VENV" >&2
  python3 -m venv "$VENV" >&2
fi

have_headers() {
  local inc
  inc="$("$PY" -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')/cmeel.prefix/include"
  [[ -f "$inc/eigen3/Eigen/Core" && -f "$inc/urdfdom_headers/urdf_model/model.h" ]]
}

if "$PY" -c 'import pinocchio, numpy' 2>/dev/null && have_headers; then
  echo "setup-reference: pinocchio $("$PY" -c 'import pinocchio; print(pinocchio.__version__)') already installed" >&2
else
  "$PY" -m pip install --quiet --disable-pip-version-check "${PKGS[@]}" >&2
fi

echo "$PY"
