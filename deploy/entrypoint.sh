#!/bin/sh
# The container's entry point: the configuration a user passes as environment variables becomes
# hvcast-server's flags. Extra arguments to `docker run` are passed on to the server.
set -e
set -- --listen "$HVCAST_LISTEN" --backend "$HVCAST_BACKEND" \
  --max-sessions "$HVCAST_MAX_SESSIONS" --max-viewers "$HVCAST_MAX_VIEWERS" \
  --max-side "$HVCAST_MAX_SIDE" "$@"
# An empty or missing scene folder serves the built-in scenes only.
if [ -n "$HVCAST_SCENES" ] && [ -d "$HVCAST_SCENES" ]; then
  set -- --scenes "$HVCAST_SCENES" "$@"
fi
if [ -n "$HVCAST_API_TOKEN" ]; then
  set -- --api-token "$HVCAST_API_TOKEN" "$@"
fi
exec /opt/hvcast/bin/hvcast-server "$@"
