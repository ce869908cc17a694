#!/usr/bin/env bash
# Installs the Debian packages mpseq needs when any is missing, then configures and builds.
# Usage: scripts/setup.sh [build-dir] [extra cmake args...]
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(cmake g++ pkg-config ccache libcpp-httplib-dev nlohmann-json3-dev libeigen3-dev libspdlog-dev libfmt-dev
          libgtest-dev libgmock-dev libbenchmark-dev libvalijson-dev prometheus-cpp-dev libcli11-dev
          libsqlite3-dev sqlite3 libssl-dev libpq-dev postgresql)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

BUILD_DIR="${1:-build}"
shift || true
export CCACHE_DIR="${CCACHE_DIR:-$HOME/.cache/ccache}"
# Four configurations (release, asan, tsan, fuzz) share the cache: room for all of them.
export CCACHE_MAXSIZE="${CCACHE_MAXSIZE:-12G}"
# CI builds a fresh clone in another folder: hash paths relative to the checkout so the cache hits.
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=true
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo "$@" >/dev/null
cmake --build "$BUILD_DIR" -j"$(nproc)"
