#!/usr/bin/env bash
# The browser client: builds, starts hvcast-server (loopback) and hvcast-web in front of it, and
# prints the page's address; Ctrl-C stops both.
#   HVCAST_WEB_LISTEN   where browsers connect (127.0.0.1:8080; 0.0.0.0:8080 for a classroom)
#   HVCAST_PORT         the server's loopback port (50152)
#   HVCAST_WEB_ARGS     more hvcast-web flags, e.g. "--allow-host class.example" where browsers
#                       reach the gateway by a name rather than an IP address
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
listen=${HVCAST_WEB_LISTEN:-127.0.0.1:8080}
port=${HVCAST_PORT:-50152}
./build/server/hvcast-server --listen "127.0.0.1:$port" --log-level warn &
server=$!
trap 'kill $server $web 2>/dev/null || true; wait 2>/dev/null || true' EXIT
web=""
# shellcheck disable=SC2086  # HVCAST_WEB_ARGS is a list of flags
./build/client/web/hvcast-web --server "127.0.0.1:$port" --listen "$listen" ${HVCAST_WEB_ARGS:-} &
web=$!
echo "open http://$listen/?scene=hcn-hnc   (Ctrl-C stops)"
wait $web
