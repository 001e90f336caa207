#!/usr/bin/env bash
# Installs every Debian 12 package that hvcast needs to build, test and run; with the argument
# "fuzz", also clang-14 for the fuzz targets (scripts/fuzz.sh); with "browser", Chromium for the
# browser client's tests (tests/client/web/browser/; Node.js and npm come with the machine:
# Debian's npm package conflicts with them).
# Runs as root (CI does); elsewhere it uses sudo. Packages already present are not touched,
# so a second run costs nothing; a fresh machine gets `apt-get update` first.
set -euo pipefail

packages=(
  build-essential cmake pkg-config ca-certificates git
  libgrpc++-dev protobuf-compiler-grpc libprotobuf-dev protobuf-compiler
  libturbojpeg0-dev libjpeg62-turbo-dev libpng-dev zlib1g-dev
  libopus-dev libogg-dev opus-tools
  libspdlog-dev libfmt-dev libboost-dev
  libgtest-dev libgmock-dev googletest
  openssl libssl-dev python3
  python3-grpcio python3-protobuf python3-pytest python3-pip python3-venv python3-setuptools
  python3-numpy python3-pil python3-tqdm python3-nbformat
  prometheus nginx buildah podman runc catatonit python3-yaml
)
for extra in "$@"; do
  case "$extra" in
    fuzz) packages+=(clang-14) ;;
    browser) packages+=(chromium fonts-dejavu-core) ;;
    *) echo "setup-debian.sh: unknown set '$extra' (fuzz, browser)" >&2; exit 2 ;;
  esac
done

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if ((${#missing[@]})); then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  echo "hvcast setup: installing ${missing[*]}"
  $sudo apt-get update
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y --no-install-recommends "${missing[@]}"
fi
