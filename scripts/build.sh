#!/usr/bin/env bash
# Configures and builds hvcast in build/ (Release, tests on). CUDA is used where nvcc exists.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup-debian.sh
if [ -z "${CUDACXX:-}" ] && ! command -v nvcc >/dev/null && [ -x /usr/local/cuda/bin/nvcc ]; then
  export CUDACXX=/usr/local/cuda/bin/nvcc
fi
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release ${HVCAST_CMAKE_ARGS:-}
cmake --build build -j "$(nproc)"
