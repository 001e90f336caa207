#!/usr/bin/env bash
# Writes the nginx configuration (an http-level snippet, for /etc/nginx/conf.d/) that puts
# several hvcast-server replicas behind one gRPC address:
#   bash deploy/nginx/make-config.sh LISTEN NAME=HOST:PORT [NAME=HOST:PORT ...] > hvcast.conf
# e.g. make-config.sh 0.0.0.0:50051 r1=10.0.0.11:50051 r2=10.0.0.12:50051
# Each NAME must be the replica's --replica-id. README.md beside this says how routing works.
set -euo pipefail
[ $# -ge 2 ] || { sed -n '2,7p' "$0" >&2; exit 2; }
listen=$1
shift
names=() addresses=()
for r in "$@"; do
  name=${r%%=*} address=${r#*=}
  [[ "$name" =~ ^[a-z0-9-]{1,32}$ ]] || { echo "make-config.sh: replica name '$name' is not 1-32 of a-z, 0-9, '-'" >&2; exit 2; }
  [[ "$address" =~ ^[^=]+:[0-9]+$ ]] || { echo "make-config.sh: '$r' is not NAME=HOST:PORT" >&2; exit 2; }
  names+=("$name") addresses+=("$address")
done

echo "# hvcast: ${#names[@]} replicas behind $listen (made by deploy/nginx/make-config.sh)."
echo "# Calls of a shared session carry its id as 'hvcast-session' metadata; the id begins with"
echo "# the replica's name, which picks that replica's upstream. Everything else is spread."
echo "map \$http_hvcast_session \$hvcast_upstream {"
echo "    default hvcast_replicas;"
for n in "${names[@]}"; do echo "    ~^${n}\\. hvcast_replica_${n};"; done
echo "}"
echo
echo "upstream hvcast_replicas {"
echo "    least_conn;"
for a in "${addresses[@]}"; do echo "    server $a max_fails=1 fail_timeout=10s;"; done
echo "}"
for i in "${!names[@]}"; do
  echo "upstream hvcast_replica_${names[$i]} {"
  echo "    server ${addresses[$i]};"
  echo "}"
done
cat <<CONF

server {
    listen $listen http2;
    # Streams last as long as a session: no proxy timeout cuts them.
    grpc_read_timeout 1d;
    grpc_send_timeout 1d;
    client_max_body_size 64m;
    location / {
        grpc_pass grpc://\$hvcast_upstream;
        # A replica that refuses the connection or goes away: unary calls try another.
        grpc_next_upstream error timeout http_502 http_503;
        grpc_next_upstream_tries 2;
        grpc_set_header X-Real-IP \$remote_addr;
    }
}
CONF
