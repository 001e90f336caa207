#!/usr/bin/env bash
# Installs what is needed, builds, and runs the whole test suite and the fuzzers (fails when a
# test fails or a fuzzer finds a crash).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
# The browser client's tests: Debian's Chromium, and puppeteer-core at the lock file's version.
bash scripts/setup-debian.sh browser
(cd tests/client/web/browser && npm ci --no-audit --no-fund --loglevel=error)
# Every path the docs and comments name exists, and no README links outside the repository.
python3 scripts/check-paths.py
# The fuzz targets, each for a bounded time (clang-14 with libFuzzer, ASan and UBSan), first, so
# that ctest's summary is the run's last word.
FUZZ_SECONDS=${FUZZ_SECONDS:-30} bash scripts/fuzz.sh
ctest --test-dir build --output-on-failure -j "$(nproc)"
