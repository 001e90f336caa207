#!/usr/bin/env bash
# Builds hvcast with CUDA and gathers its programs (and test binaries) with every shared
# library they load, glibc's own aside, into one folder that runs on a GPU host with no package
# access:   deploy/bundle.sh [OUT_DIR]   (default: bundle/)
# Run there with:  LD_LIBRARY_PATH=$PWD/bundle/lib bundle/bin/hvcast-inspect ...
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-bundle}
build=${HVCAST_BUNDLE_BUILD:-build-bundle}
bash scripts/setup-debian.sh
export CUDACXX=${CUDACXX:-/usr/local/cuda/bin/nvcc}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DHVCAST_WITH_CUDA=ON ${HVCAST_CMAKE_ARGS:-}
cmake --build "$build" -j "$(nproc)"
grep -q 'HVCAST_HAVE_CUDA:INTERNAL=ON\|CMAKE_CUDA_COMPILER:' "$build/CMakeCache.txt" || {
  echo "bundle: CUDA was not found; a GPU bundle needs nvcc" >&2; exit 1; }

rm -rf "$out"
mkdir -p "$out/bin" "$out/lib"
programs=$(find "$build" -maxdepth 3 -type f -executable \( -name 'hvcast-*' -o -name 'hvcast_*_tests' \) \
  -not -path '*/CMakeFiles/*')
for p in $programs; do cp "$p" "$out/bin/"; done
# The test binaries find their fixtures beside them (tests/test_support.h), so the bundle runs
# from any folder.
cp -r tests/data "$out/bin/test-data"
# Every library the programs load except glibc's (and the driver's libcuda, which the host has).
for p in "$out"/bin/hvcast*; do
  ldd "$p" | awk '/=>/ {print $3}' | while read -r lib; do
    case "$(basename "$lib")" in
      libc.so*|libm.so*|libdl.so*|librt.so*|libpthread.so*|ld-linux*|libcuda.so*) ;;
      *) [ -f "$out/lib/$(basename "$lib")" ] || cp -L "$lib" "$out/lib/" ;;
    esac
  done
done
strip --strip-unneeded "$out"/bin/hvcast* "$out"/lib/* 2>/dev/null || true
du -sh "$out"
