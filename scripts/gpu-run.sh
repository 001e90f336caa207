#!/usr/bin/env bash
# Runs on the GPU machine over a carried bundle (deploy/bundle.sh): names the card, runs every
# test binary (CUDA suites included) and the benchmarks, and writes a few files under $OUT
# (the device tool brings back at most eight):
#   tests.log      each test binary's output
#   bench.log      the card, then every benchmark (SDF, render, streaming)
#   accuracy.md/.csv/.svg   hvcast-bench accuracy on the CUDA backend
#   memcheck.log   compute-sanitizer memcheck over the CUDA tests (memcheck part)
#   profile.log    ncu over the EDT's and the light sweep's kernels (profile part)
#   render-profile.log  ncu over the 720p render kernel at the default register cap (renderprofile)
#   bash scripts/gpu-run.sh [BUNDLE_DIR|BUNDLE.tar.xz] [tests,memcheck,quick,bench,cpubench,stream,pool,upload,workers,accuracy,devices,profile,renderprofile]
# (bench: the CUDA benchmarks with their same-run baselines; cpubench: the CPU backend's figures
# on the GPU host)
set -uo pipefail
cd "$(dirname "$0")/.."
bundle=${1:-bundle}
# A tarball from scripts/gpu-pack.sh, carried instead of the folder: unpacked here first.
if [[ $bundle == *.tar.xz ]]; then
  tar -xJf "$bundle" || exit 1
  bundle=bundle
fi
parts=${2:-tests,bench,cpubench,stream,pool,accuracy}
has() { [[ ",$parts," == *",$1,"* ]]; }
out=${OUT:-out/gpu}
mkdir -p "$out"
export LD_LIBRARY_PATH="$PWD/$bundle/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
export HVCAST_DATA_DIR="$PWD/data"
export HVCAST_TEST_DATA_DIR="$PWD/tests/data"
bin="$bundle/bin"
status=0
nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv | tee "$out/bench.log"
lscpu | grep -E '^Model name|^CPU\(s\)' >> "$out/bench.log"

if has tests; then
  : > "$out/tests.log"
  for t in "$bin"/hvcast_*_tests; do
    echo "===== $(basename "$t")" >> "$out/tests.log"
    timeout "${TEST_TIMEOUT:-400}" "$t" --gtest_brief=1 >> "$out/tests.log" 2>&1 || status=1
  done
  grep -E '^=====|^\[  (PASSED|FAILED|SKIPPED) |^\[  FAILED  \]' "$out/tests.log"
fi

if has memcheck; then
  # Memory errors, leaks and failed CUDA API calls in the CUDA tests.
  timeout 400 compute-sanitizer --tool memcheck --leak-check full \
    "$bin/hvcast_core_tests" --gtest_brief=1 \
    --gtest_filter='*Cuda*:*Backend*:*Renderer*:*RenderOutputs*:*LightSweep*' \
    > "$out/memcheck.log" 2>&1 || status=1
  grep -E 'ERROR SUMMARY|LEAK SUMMARY|Program hit|PASSED|FAILED' "$out/memcheck.log" | sort | uniq -c | head -20
fi

run() {  # one benchmark, appended to bench.log and echoed
  echo "===== $*" >> "$out/bench.log"
  timeout 300 "$@" >> "$out/bench.log" 2>&1 || { status=1; echo "(failed: $*)" >> "$out/bench.log"; }
}
if has bench; then
  # The CUDA figures; the light sweep's launch-per-slice baseline runs in the same call.
  run "$bin/hvcast-bench" sdf --backend cuda --size 256 --repeat 5
  run "$bin/hvcast-bench" render --backend cuda --size 1920x1080 --repeat 50
  run "$bin/hvcast-bench" render --backend cuda --size 3840x2160 --repeat 20
  # A sparse volume like the issue's synthetic one: the scene padded onto 256^3.
  run "$bin/hvcast-bench" render --backend cuda --size 1920x1080 --repeat 20 --padded 256
fi
if has cpubench; then
  run "$bin/hvcast-bench" sdf --backend cpu --size 256 --repeat 3
  run "$bin/hvcast-bench" render --backend cpu --size 640x480 --repeat 5
  run "$bin/hvcast-bench" audio
fi
if has bench; then
  grep -vE '^(EDT|re-eval)' "$out/bench.log" | tail -n 40
fi

if has stream; then
  # Streaming over loopback gRPC (server in process, clients on threads); each figure with its
  # baselines in the same run: nvJPEG on the GPU, libjpeg-turbo from the backend's YUV planes,
  # libjpeg-turbo from RGB.
  # Shorter runs for a scarce machine: STREAM_SECONDS, CLIENTS_GPU, CLIENTS_YUV, CLIENTS_RGB,
  # VIEWERS (VIEWERS=none skips the fan-out run).
  s="$bin/hvcast-bench-stream"
  secs=${STREAM_SECONDS:-5}
  for from in gpu yuv rgb; do
    run "$s" single --backend cuda --size 1920x1080 --seconds "$secs" --encode-threads 12 --jpeg-from $from
  done
  for graph in off on; do  # scrubbing time: the chain op by op, then as one CUDA graph
    run "$s" single --backend cuda --size 1920x1080 --seconds "$secs" --encode-threads 12 \
      --jpeg-from gpu --moves time --node-graph $graph
  done
  if has pool; then
    HVCAST_BENCH_POOL_OFF=1 run "$s" pool --backend cuda --size 1920x1080 --seconds "$secs" --encode-threads 12
    run "$s" pool --backend cuda --size 1920x1080 --seconds "$secs" --encode-threads 12
  fi
  run "$s" many --backend cuda --size 1280x720 --fps 30 --seconds "$secs" \
    --clients "${CLIENTS_GPU:-50,100,150,200,250}" --encode-threads 14 --jpeg-from gpu
  run "$s" many --backend cuda --size 1280x720 --fps 30 --seconds "$secs" \
    --clients "${CLIENTS_YUV:-10,25,50,75,100,125,150}" --encode-threads 14 --jpeg-from yuv
  run "$s" many --backend cuda --size 1280x720 --fps 30 --seconds "$secs" \
    --clients "${CLIENTS_RGB:-10,25,50,75,100}" --encode-threads 14 --jpeg-from rgb
  if [[ ${VIEWERS:-} != none ]]; then
    # Frame bytes shared by every viewer's stream (the server's way) against copied into each.
    for share in off on; do
      run "$s" viewers --backend cuda --size 1920x1080 --fps 60 --seconds "$secs" \
        --viewers "${VIEWERS:-50,200,500}" --encode-threads 14 --share-frames $share
    done
  fi
  grep -E '^=====|one client|sessions sustained|viewers fed|buffer pool|not sustained' "$out/bench.log"
fi

if has upload; then
  # Uploads (docs/upload.md): throughput against a plain socket copy in the same run, and the
  # last byte to the new scene's first frame, on CUDA and, for comparison, the CPU backend.
  run "$bin/hvcast-bench-upload" --backend cuda --mib 256 --repeat 5
  run "$bin/hvcast-bench-upload" --backend cuda --mib 16 --repeat 5 --size 1920x1080
  run "$bin/hvcast-bench-upload" --backend cpu --mib 16 --repeat 3
fi

if has workers; then
  # Where 200 independent 720p30 sessions stop (issue 15): a 720p frame's GPU time, then the
  # sessions against the render workers that keep frames in flight (the default is 8 per device).
  run "$bin/hvcast-bench" render --backend cuda --size 1280x720 --repeat 20
  for w in 4 8 12 16; do
    run "$bin/hvcast-bench-stream" many --backend cuda --size 1280x720 --fps 30 --seconds 3 \
      --clients 150,200,250 --encode-threads 14 --jpeg-from gpu --render-workers $w
  done
  grep -E '^=====|^SDF skipping|sessions sustained|sessions 1280x720' "$out/bench.log" | tail -n 30
fi

if has devices; then
  # Several GPUs (issue 23): independent 720p30 sessions on 1, 2, 4 and 8 of the host's devices
  # (goal: linear within 10 %), then one shared 1080p60 session's viewers on all of them.
  s="$bin/hvcast-bench-stream"
  gpus=$(nvidia-smi -L | wc -l)
  for k in 1 2 4 8; do
    (( k <= gpus )) || break
    run "$s" many --backend cuda --size 1280x720 --fps 30 --seconds "${STREAM_SECONDS:-5}" \
      --clients "${CLIENTS_PER_GPU:-150,200,250}" --devices "$(seq -s, 0 $((k - 1)))" \
      --encode-threads 14 --jpeg-from gpu
  done
  run "$s" viewers --backend cuda --size 1920x1080 --fps 60 --seconds "${STREAM_SECONDS:-5}" \
    --viewers "${VIEWERS:-200,500,1000}" --devices all --encode-threads 14
  grep -E '^=====|sessions sustained|viewers fed|not sustained' "$out/bench.log"
fi

if has profile; then
  # Where the EDT's and the light sweep's kernel time goes: ncu's speed-of-light, occupancy and
  # launch sections for one distance transform's kernels and two tile launches of the sweep.
  for what in "seed_kernel|edt_|correct_|finalize_kernel 5" "light_tile_kernel 3"; do
    set -- $what
    timeout 300 ncu -k "regex:$1" --launch-count "$2" --section SpeedOfLight --section Occupancy \
      --section LaunchStats "$bin/hvcast-bench" sdf --backend cuda --size 256 --repeat 1 \
      >> "$out/profile.log" 2>&1 || status=1
  done
  grep -E '^  [a-z_:]+kernel|Duration|Memory Throughput|Compute \(SM\) Throughput|Achieved Occupancy|Registers Per' \
    "$out/profile.log" | head -80
fi

if has renderprofile; then
  # Where a 720p frame's render kernel time goes at the default register cap (issue 15's 200
  # sessions): warp stalls, issue, pipes and memory for two launches of the default rows.
  timeout 300 ncu -k regex:render_kernel_bounded --launch-skip 4 --launch-count 2 \
    --section SpeedOfLight --section Occupancy --section LaunchStats --section WarpStateStats \
    --section ComputeWorkloadAnalysis --section MemoryWorkloadAnalysis --section SchedulerStats \
    --section InstructionStats "$bin/hvcast-bench" render --backend cuda --size 1280x720 --repeat 3 \
    > "$out/render-profile.log" 2>&1 || status=1
  grep -E '^  void|Duration|Registers Per|Achieved Occupancy|Compute \(SM\) Throughput|Memory Throughput|Stall|Issued Warp' \
    "$out/render-profile.log" | head -60
fi

if has quick; then
  # The short batch for a scarce machine (about two minutes after the tests): the light sweep's
  # tiles and the time-change re-evaluation against their baselines, where a render's wall time
  # goes, one streaming client, 200 independent sessions, 500 viewers with shared and with
  # copied frame bytes, and memcheck over the sweep, the render outputs and the node operations.
  run "$bin/hvcast-bench" sdf --backend cuda --size 256 --repeat 3
  run "$bin/hvcast-bench" render --backend cuda --size 1920x1080 --repeat 20
  run "$bin/hvcast-bench-stream" single --backend cuda --size 1920x1080 --seconds 2 \
    --encode-threads 12 --jpeg-from gpu
  # One client scrubbing time (every frame a re-evaluation): the chain op by op (the default),
  # then as one CUDA graph.
  for graph in off on; do
    run "$bin/hvcast-bench-stream" single --backend cuda --size 1920x1080 --seconds 2 \
      --encode-threads 12 --jpeg-from gpu --moves time --node-graph $graph
  done
  # The default, then 16-bit texels (half the texture memory; off by default).
  for variant in "--texels float" "--texels half"; do
    # shellcheck disable=SC2086  # the variant is two words
    run "$bin/hvcast-bench-stream" many --backend cuda --size 1280x720 --fps 30 --seconds 3 \
      --clients 200 --encode-threads 14 --jpeg-from gpu $variant
  done
  for share in off on; do
    run "$bin/hvcast-bench-stream" viewers --backend cuda --size 1920x1080 --fps 60 --seconds 3 \
      --viewers 500 --encode-threads 14 --share-frames $share
  done
  timeout 120 compute-sanitizer --tool memcheck "$bin/hvcast_core_tests" --gtest_brief=1 \
    --gtest_filter='LightSweep*:*RenderOutputs*:*Warp*:*Primitive*:*Resident*:*DistanceTransform*:*NodeBatch*' \
    > "$out/memcheck.log" 2>&1 || status=1
  grep -E 'ERROR SUMMARY|API error|PASSED|FAILED' "$out/memcheck.log" | sort | uniq -c | head
  grep -E '^=====|^(EDT|sweep|re-eval)|speed-up|waiting for|one client|sessions sustained|viewers fed|not sustained' \
    "$out/bench.log"
fi

if has accuracy; then
  timeout 400 "$bin/hvcast-bench" accuracy --backend cuda ${ACC_REPEAT:+--repeat $ACC_REPEAT} --out "$out" \
    > "$out/accuracy.log" 2>&1 || status=1
  cat "$out/accuracy.log" >> "$out/bench.log"
  rm -f "$out/accuracy.log"
  tail -n 8 "$out/accuracy.md"
fi
exit $status
