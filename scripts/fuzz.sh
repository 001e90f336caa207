#!/usr/bin/env bash
# Fuzzes the cube reader, the scene JSON loader, the server's request validation and the
# gateway's handling of what browsers send (WebSocket updates, HTTP requests) and the wavefunction
# readers (Molden, FCHK, XYZ trajectories) with
# libFuzzer (Debian's clang-14), each for FUZZ_SECONDS (default 30), from the seed corpora in
# tests/data/fuzz/. Builds in build-fuzz/ with AddressSanitizer and UBSan. A crash fails the run
# and leaves the input in out/fuzz/: copy it into tests/data/fuzz-regressions/TARGET/ (the test
# suite replays those, tests/fuzz/replay_test.cpp) and fix the code.
#   bash scripts/fuzz.sh [TARGET...]   (cube_reader scene_json request gateway wavefunction)
set -euo pipefail
cd "$(dirname "$0")/.."
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(cube_reader scene_json request gateway wavefunction)
seconds=${FUZZ_SECONDS:-30}
bash scripts/setup-debian.sh fuzz
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang-14 \
  -DCMAKE_CXX_COMPILER=clang++-14 -DHVCAST_WITH_CUDA=OFF -DHVCAST_BUILD_TESTS=OFF \
  -DHVCAST_FUZZ=ON > build-fuzz.log 2>&1 || { cat build-fuzz.log; exit 1; }
cmake --build build-fuzz -j "$(nproc)" --target "${targets[@]/#/hvcast-fuzz-}" >> build-fuzz.log 2>&1 ||
  { tail -n 40 build-fuzz.log; exit 1; }
mkdir -p out/fuzz
export HVCAST_DATA_DIR="$PWD/data"
status=0
for t in "${targets[@]}"; do
  work=$(mktemp -d)
  cp tests/data/fuzz/"$t"/* "$work"/
  [ -d tests/data/fuzz-regressions/"$t" ] && cp tests/data/fuzz-regressions/"$t"/* "$work"/ 2>/dev/null || true
  echo "== fuzzing $t for ${seconds} s"
  if ! build-fuzz/tests/fuzz/hvcast-fuzz-"$t" -max_total_time="$seconds" -rss_limit_mb=2048 \
      -timeout=10 -max_len=65536 -print_final_stats=1 -artifact_prefix=out/fuzz/"$t"- \
      "$work" > out/fuzz/"$t".log 2>&1; then
    status=1
    echo "fuzz: $t found a failure; its input is in out/fuzz/ (log: out/fuzz/$t.log):"
    grep -E 'ERROR|SUMMARY|Test unit written' out/fuzz/"$t".log | head -n 10
  fi
  grep -E '^stat::number_of_executed_units|^stat::peak_rss_mb' out/fuzz/"$t".log | tr '\n' ' '
  echo
  rm -rf "$work"
done
exit $status
