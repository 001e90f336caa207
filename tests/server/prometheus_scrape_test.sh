#!/usr/bin/env bash
# Debian's Prometheus scrapes a real hvcast-server's /metrics: the target is up, and the frames
# a client rendered show in Prometheus' own query API. Exits 77 (skipped) without prometheus.
#   tests/server/prometheus_scrape_test.sh BUILD_DIR
set -euo pipefail
build=${1:?usage: prometheus_scrape_test.sh BUILD_DIR}
command -v prometheus >/dev/null || { echo "SKIP: no prometheus (Debian: apt-get install prometheus)"; exit 77; }
python=$(command -v /usr/bin/python3 || command -v python3)
work=$(mktemp -d)
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; rm -rf "$work"; }
trap cleanup EXIT
free_port() { "$python" -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])'; }
grpc_port=$(free_port); metrics_port=$(free_port); prom_port=$(free_port)
root=$(cd "$(dirname "$0")/../.." && pwd)

HVCAST_DATA_DIR="$root/data" "$build/server/hvcast-server" --backend cpu \
  --listen "127.0.0.1:$grpc_port" --metrics-listen "127.0.0.1:$metrics_port" > "$work/server.log" 2>&1 &
pids+=($!)
cat > "$work/prometheus.yml" <<YAML
global:
  scrape_interval: 1s
scrape_configs:
  - job_name: hvcast
    static_configs:
      - targets: ["127.0.0.1:$metrics_port"]
YAML
prometheus --config.file="$work/prometheus.yml" --storage.tsdb.path="$work/data" \
  --web.listen-address="127.0.0.1:$prom_port" > "$work/prometheus.log" 2>&1 &
pids+=($!)

for _ in $(seq 60); do grep -q "listening on" "$work/server.log" && break; sleep 0.5; done
"$build/client/hvcast-client" --server "127.0.0.1:$grpc_port" frame --size 64x48 --out "$work/f.jpg" >/dev/null
"$build/client/hvcast-client" --server "127.0.0.1:$grpc_port" frame --scene no-such --out "$work/g.jpg" \
  >/dev/null 2>&1 || true

# Prometheus' answer to a query: the first sample's value, or nothing yet.
query() {
  "$python" - "$prom_port" "$1" <<'PY'
import json, sys, urllib.parse, urllib.request
port, q = sys.argv[1], sys.argv[2]
try:
    with urllib.request.urlopen(f"http://127.0.0.1:{port}/api/v1/query?query={urllib.parse.quote(q)}", timeout=5) as r:
        result = json.load(r)["data"]["result"]
        print(result[0]["value"][1] if result else "")
except Exception:
    print("")
PY
}
for _ in $(seq 60); do
  up=$(query 'up{job="hvcast"}')
  frames=$(query 'hvcast_frames_rendered_total')
  refused=$(query 'hvcast_requests_refused_total{reason="NOT_FOUND"}')
  if [ "$up" = "1" ] && [ "${frames:-0}" -ge 1 ] 2>/dev/null && [ "${refused:-0}" = "1" ]; then
    echo "prometheus scraped hvcast: up=$up frames_rendered=$frames refused{NOT_FOUND}=$refused"
    exit 0
  fi
  sleep 1
done
echo "prometheus never saw the frames: up='$up' frames='$frames' refused='$refused'"
tail -5 "$work/prometheus.log"; tail -5 "$work/server.log"
exit 1
