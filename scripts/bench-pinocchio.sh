#!/usr/bin/env bash
# Time Pinocchio's C++ algorithms on the given URDFs, as the yardstick for cojump's own
# benchmarks. Prints one JSON line per URDF (see bench_pinocchio.cpp).
#   usage: scripts/bench-pinocchio.sh URDF [URDF...]
#   env:   COJUMP_REF_VENV          venv made by scripts/setup-reference.sh (default .venv-ref)
#          COJUMP_PIN_BENCH_FOOT    BODY frame for the Jacobian timing (default FL_foot)
# The algorithms are instantiated from the headers with -march=native (no
# PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION), as Pinocchio's own benchmarks do; only the URDF
# parser runs from the wheel's libraries.
set -euo pipefail

REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
VENV="${COJUMP_REF_VENV:-$REPO/.venv-ref}"
FOOT="${COJUMP_PIN_BENCH_FOOT:-FL_foot}"
SRC="$REPO/scripts/bench_pinocchio.cpp"
OUT="$REPO/target/pinocchio-bench"

die() { echo "bench-pinocchio: $*" >&2; exit 1; }
[[ $# -ge 1 ]] || die "usage: $0 URDF [URDF...]"
[[ -x "$VENV/bin/python" ]] || die "no venv at $VENV; run scripts/setup-reference.sh first"
PREFIX="$("$VENV/bin/python" -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')/cmeel.prefix"
for f in include/pinocchio/config.hpp include/eigen3/Eigen/Core \
         include/urdfdom_headers/urdf_model/model.h lib/libpinocchio_parsers.so; do
  [[ -e "$PREFIX/$f" ]] || die "missing $PREFIX/$f; run scripts/setup-reference.sh"
done
command -v g++ >/dev/null || die "g++ not found"

# Defines below are the INTERFACE_COMPILE_DEFINITIONS of pinocchio's exported CMake targets
# (lib/cmake/pinocchio/pinocchioTargets.cmake); the urdfdom_headers version must match the
# wheel's build (3.0.0) because urdf.hpp switches on it.
# The wheel's libraries are built for generic x86-64, where Eigen aligns to 16 bytes and
# trusts malloc's alignment. -march=native (AVX/AVX-512) would raise both, changing the
# layout of, and the allocator behind, the Model that the URDF parser in
# libpinocchio_parsers.so fills in: that segfaults. Pinning both back to 16 keeps the ABI
# while still letting Eigen vectorise with AVX through unaligned loads.
FLAGS=(-O3 -march=native -DNDEBUG -std=c++17
  -DEIGEN_MAX_ALIGN_BYTES=16 -DEIGEN_MALLOC_ALREADY_ALIGNED=1
  -DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30
  -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_FUSION_INVOKE_MAX_ARITY=12
  -DPINOCCHIO_WITH_URDFDOM -DPINOCCHIO_URDFDOM_HEADERS_MAJOR_VERSION=3
  -DPINOCCHIO_URDFDOM_HEADERS_MINOR_VERSION=0 -DPINOCCHIO_URDFDOM_HEADERS_PATCH_VERSION=0
  -I"$PREFIX/include" -I"$PREFIX/include/eigen3" -I"$PREFIX/include/urdfdom"
  -I"$PREFIX/include/urdfdom_headers")
LIBS=(-L"$PREFIX/lib" -Wl,-rpath,"$PREFIX/lib" -lpinocchio_parsers -lpinocchio_default
  -lurdfdom_model)

# Compiling takes about a minute, so reuse the binary while source and command are unchanged.
mkdir -p "$OUT"
BIN="$OUT/bench_pinocchio"
CMD="g++ ${FLAGS[*]} $SRC -o $BIN ${LIBS[*]}"
if [[ ! -x "$BIN" || "$SRC" -nt "$BIN" || "$(cat "$BIN.cmd" 2>/dev/null)" != "$CMD" ]]; then
  echo "bench-pinocchio: compiling $BIN (about a minute; log in $BIN.log)" >&2
  # The log keeps GCC 12's known false-positive -Wstringop-overread noise from Eigen's AVX-512
  # code out of the output; on failure show its end.
  g++ "${FLAGS[@]}" "$SRC" -o "$BIN" "${LIBS[@]}" >"$BIN.log" 2>&1 \
    || { tail -n 40 "$BIN.log" >&2; rm -f "$BIN"; die "compilation failed"; }
  echo "$CMD" > "$BIN.cmd"
fi

# Pinned to one core: no migration noise, and comparable with single-threaded cojump timings.
PIN=()
if command -v taskset >/dev/null; then PIN=(taskset -c 0); else echo "bench-pinocchio: no taskset; running unpinned" >&2; fi
for urdf in "$@"; do
  [[ -f "$urdf" ]] || die "no such URDF: $urdf"
  "${PIN[@]}" "$BIN" "$(realpath "$urdf")" "$FOOT"
done
