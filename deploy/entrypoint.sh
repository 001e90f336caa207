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
# The token stays in the environment (the server reads $HVCAST_API_TOKEN; a flag would show in
# ps); a mounted secret file is named by HVCAST_API_TOKEN_FILE.
if [ -n "$HVCAST_API_TOKEN_FILE" ]; then
  set -- --api-token-file "$HVCAST_API_TOKEN_FILE" "$@"
fi
# TLS from mounted PEM files; a client CA makes client certificates required.
if [ -n "$HVCAST_TLS_CERT" ]; then
  set -- --tls-cert "$HVCAST_TLS_CERT" --tls-key "$HVCAST_TLS_KEY" "$@"
  if [ -n "$HVCAST_TLS_CLIENT_CA" ]; then
    set -- --tls-client-ca "$HVCAST_TLS_CLIENT_CA" "$@"
  fi
fi
exec /opt/hvcast/bin/hvcast-server "$@"
