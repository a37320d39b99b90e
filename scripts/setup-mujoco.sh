#!/usr/bin/env bash
# Install (once) the MuJoCo shared library that cojump-mujoco's feature `ffi` links against:
# libmujoco.so.3.17.0 from PyPI's mujoco==3.17.0 wheel (the version mujoco-rs 7.0.0+mj-3.17.0
# binds), unpacked under $COJUMP_MUJOCO_DIR (default: <repo>/.mujoco) with a libmujoco.so
# symlink beside it, as mujoco-rs's MUJOCO_DYNAMIC_LINK_DIR wants.
# Idempotent: an existing library is left alone.
# Prints the exports on stdout (everything else goes to stderr), so:
#   eval "$(bash scripts/setup-mujoco.sh)"
set -euo pipefail

REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
DIR="${COJUMP_MUJOCO_DIR:-$REPO/.mujoco}"
VERSION=3.17.0
LIB="$DIR/lib"

if [[ ! -f "$LIB/libmujoco.so.$VERSION" ]]; then
  command -v python3 >/dev/null || { echo "setup-mujoco: python3 not found" >&2; exit 1; }
  mkdir -p "$DIR/wheel" "$LIB"
  echo "setup-mujoco: downloading PyPI's mujoco==$VERSION wheel into $DIR/wheel" >&2
  # The wheel's libmujoco does not depend on Python; any CPython tag works. Ask for this
  # interpreter's first, then a fixed tag (for interpreters the release has no wheel for).
  if ! python3 -m pip download --quiet --disable-pip-version-check --no-deps \
      --only-binary=:all: "mujoco==$VERSION" -d "$DIR/wheel" >&2; then
    python3 -m pip download --quiet --disable-pip-version-check --no-deps \
      --only-binary=:all: --python-version 3.11 --implementation cp \
      --platform manylinux_2_28_x86_64 "mujoco==$VERSION" -d "$DIR/wheel" >&2
  fi
  WHEEL="$(ls "$DIR"/wheel/mujoco-"$VERSION"-*.whl | head -n 1)"
  python3 - "$WHEEL" "$DIR" "$VERSION" <<'PY'
import os, shutil, sys, zipfile
wheel, out, version = sys.argv[1], sys.argv[2], sys.argv[3]
with zipfile.ZipFile(wheel) as z:
    for name in z.namelist():
        if name == f"mujoco/libmujoco.so.{version}":
            dest = os.path.join(out, "lib", f"libmujoco.so.{version}")
        elif name.startswith("mujoco/include/") and not name.endswith("/"):
            dest = os.path.join(out, "include", name[len("mujoco/include/"):])
        else:
            continue
        os.makedirs(os.path.dirname(dest), exist_ok=True)
        with z.open(name) as src, open(dest + ".part", "wb") as dst:
            shutil.copyfileobj(src, dst)
        os.replace(dest + ".part", dest)
PY
  [[ -f "$LIB/libmujoco.so.$VERSION" ]] || { echo "setup-mujoco: libmujoco.so.$VERSION not in $WHEEL" >&2; exit 1; }
  rm -rf "$DIR/wheel"
else
  echo "setup-mujoco: $LIB/libmujoco.so.$VERSION already installed" >&2
fi
if [[ "$(readlink "$LIB/libmujoco.so" 2>/dev/null)" != "libmujoco.so.$VERSION" ]]; then
  ln -sfn "libmujoco.so.$VERSION" "$LIB/libmujoco.so"
fi

echo "export MUJOCO_DYNAMIC_LINK_DIR=$LIB"
echo "export LD_LIBRARY_PATH=$LIB\${LD_LIBRARY_PATH:+:\$LD_LIBRARY_PATH}"
