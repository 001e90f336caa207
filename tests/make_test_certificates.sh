#!/usr/bin/env bash
# Makes a throw-away CA and a server certificate for localhost and 127.0.0.1 in DIR (ca.pem,
# server.pem, server.key readable by all, for a server running as another user): the TLS tests'
# certificates, made fresh on every run. Exits non-zero where openssl cannot.
set -euo pipefail
cd "$1"
key="-newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes"
echo "subjectAltName=DNS:localhost,IP:127.0.0.1" > server.ext
# shellcheck disable=SC2086  # the key options, split on purpose
openssl req -x509 $key -keyout ca.key -out ca.pem -days 2 -subj /CN=hvcast-test-ca 2>/dev/null
# shellcheck disable=SC2086
openssl req $key -keyout server.key -out server.csr -subj /CN=localhost 2>/dev/null
openssl x509 -req -in server.csr -CA ca.pem -CAkey ca.key -CAcreateserial -out server.pem \
  -days 2 -extfile server.ext 2>/dev/null
chmod 644 server.key
