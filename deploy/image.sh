#!/usr/bin/env bash
# Builds the hvcast-server container image FROM scratch with buildah: the bundle's programs and
# shared libraries (deploy/bundle.sh), the glibc they load (this machine's: Debian 12), the
# built-in data and an unprivileged user. No registry image is needed, and none is pulled.
#   bash deploy/image.sh [BUNDLE_DIR] [TAG]      (defaults: bundle, hvcast-server)
# The server takes its configuration from the environment (HVCAST_LISTEN, HVCAST_API_TOKEN_FILE,
# HVCAST_TLS_CERT, ...: hvcast-server --help), so the image needs no shell.
set -euo pipefail
cd "$(dirname "$0")/.."
bundle=${1:-bundle}
tag=${2:-hvcast-server}
[ -x "$bundle/bin/hvcast-server" ] || { echo "image.sh: no $bundle/bin/hvcast-server (bash deploy/bundle.sh first)" >&2; exit 2; }
command -v buildah >/dev/null || { echo "image.sh: needs buildah (Debian: apt-get install buildah)" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
root="$work/rootfs"
mkdir -p "$root/opt/hvcast/bin" "$root/opt/hvcast/lib" "$root/opt/hvcast/data" "$root/lib64" \
  "$root/lib/x86_64-linux-gnu" "$root/etc" "$root/tmp" "$root/scenes"
cp "$bundle/bin/hvcast-server" "$bundle/bin/hvcast-client" "$root/opt/hvcast/bin/"
cp -a "$bundle/lib/." "$root/opt/hvcast/lib/"
# glibc: the loader and each library the programs load from the system rather than the bundle.
cp -L /lib64/ld-linux-x86-64.so.2 "$root/lib64/"
for lib in $(LD_LIBRARY_PATH="$bundle/lib" ldd "$bundle/bin/hvcast-server" "$bundle/bin/hvcast-client" |
             awk -v b="$bundle/lib" '$2 == "=>" && $3 ~ /^\// && index($3, b) != 1 {print $3}' | sort -u); do
  cp -L "$lib" "$root/lib/x86_64-linux-gnu/"
done
cp -a data/hcn-hnc data/scenes "$root/opt/hvcast/data/"
echo "hvcast:x:10001:10001:hvcast:/nonexistent:/sbin/nologin" > "$root/etc/passwd"
echo "hvcast:x:10001:" > "$root/etc/group"
chmod 1777 "$root/tmp"
cat > "$work/Containerfile" <<'CONTAINERFILE'
FROM scratch
COPY rootfs/ /
ENV LD_LIBRARY_PATH=/opt/hvcast/lib:/usr/lib/x86_64-linux-gnu \
    HVCAST_DATA_DIR=/opt/hvcast/data \
    HVCAST_LISTEN=0.0.0.0:50051 \
    HVCAST_BACKEND=auto
USER 10001:10001
EXPOSE 50051
# ListScenes through the thin client (it takes $HVCAST_API_TOKEN as the server does).
HEALTHCHECK --interval=15s --timeout=5s --start-period=20s --retries=3 \
  CMD ["/opt/hvcast/bin/hvcast-client", "--server", "127.0.0.1:50051", "list"]
ENTRYPOINT ["/opt/hvcast/bin/hvcast-server"]
CONTAINERFILE
buildah bud --isolation chroot --format docker --layers=false -t "$tag" -f "$work/Containerfile" "$work"
