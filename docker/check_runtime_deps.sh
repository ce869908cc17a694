#!/usr/bin/env bash
# Docker cannot run on the development machines, so this checks what it can of docker/Dockerfile
# without it: every shared library the built `mpseq` links (ldd) comes from a Debian package that
# the runtime stage installs, or one they depend on, or the bookworm-slim base (libc6, libgcc-s1,
# libstdc++6). The machine is Debian bookworm, like the image. apt-cache reads the local lists only.
# Usage: docker/check_runtime_deps.sh [binary=build/mpseq]
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
BIN="${1:-$ROOT/build/mpseq}"
[ -x "$BIN" ] || { echo "no binary at $BIN"; exit 1; }
# The runtime stage's package list: the apt-get install line after 'AS runtime'.
runtime=$(awk '/^FROM .* AS runtime/ {on = 1} on && /apt-get install/ {getline; print; exit}' "$ROOT/docker/Dockerfile" |
          tr -d '\\' | xargs)
echo "runtime packages: $runtime"
allowed=$( { echo libc6 libgcc-s1 libstdc++6 $runtime | tr ' ' '\n';
             apt-cache depends --recurse --no-recommends --no-suggests --no-conflicts --no-breaks \
               --no-replaces --no-enhances $runtime 2>/dev/null | grep -v '^ ' | grep -v '^<'; } |
           sed 's/:.*//' | sort -u)
missing=0
while read -r lib; do
  pkg=$(dpkg -S "$(readlink -f "$lib")" 2>/dev/null | head -n1 | cut -d: -f1 || true)
  [ -z "$pkg" ] && pkg=$(dpkg -S "$lib" 2>/dev/null | head -n1 | cut -d: -f1 || true)
  if grep -qx "$pkg" <<<"$allowed"; then
    echo "  ok   $lib ($pkg)"
  else
    echo "  MISSING $lib (${pkg:-no package}) is not installed by the runtime stage"
    missing=$((missing + 1))
  fi
done < <(ldd "$BIN" | awk '$3 ~ /^\// {print $3}')
if [ "$missing" -eq 0 ]; then echo "docker runtime deps: 1 passed, 0 failed"; else echo "docker runtime deps: 0 passed, 1 failed"; exit 1; fi
