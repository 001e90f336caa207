#!/usr/bin/env bash
# The main job: installs what is needed, builds, starts hvcast-server on the built-in HCN -> HNC
# scene (loopback), and runs hvcast-client against it, leaving frames and audio in out/quickstart:
#   sweep/frame-0001.jpg ... frame-0048.jpg   the reaction path, camera orbiting half a turn
#   sweep/audio.opus                          the N-C bond as a plucked string (Ogg Opus)
#   frame.jpg                                 one final-quality 1280x720 frame of the TS
#   interactive.txt                           a scripted interactive session's fps and latency
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
out=${HVCAST_OUT:-out/quickstart}
port=${HVCAST_PORT:-50151}
mkdir -p "$out"
./build/server/hvcast-server --listen "127.0.0.1:$port" --log-level warn &
server=$!
trap 'kill -INT $server 2>/dev/null || true; wait $server 2>/dev/null || true' EXIT
client="./build/client/hvcast-client --server 127.0.0.1:$port"
for _ in $(seq 100); do $client list >/dev/null 2>&1 && break; sleep 0.1; done
$client list
$client describe hcn-hnc
$client frame --time 0.6 --size 1280x720 --quality final --out "$out/frame.jpg"
$client sweep --from 0 --to 1 --frames 48 --orbit-deg 180 --size 640x480 \
  --audio-probe nc-bond --audio-seconds 6 --out "$out/sweep"
$client interact --size 640x480 --seconds 3 --out "$out/interactive" | tee "$out/interactive.txt"
$client stats
echo "hvcast quickstart: frames in $out/sweep, audio in $out/sweep/audio.opus, $out/frame.jpg"
