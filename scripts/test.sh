#!/usr/bin/env bash
# Installs what is needed, builds, and runs the whole test suite (fails when a test fails).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j "$(nproc)"
