#!/usr/bin/env bash
# Sets up (Debian packages, build) and runs every test: the ctest suites (unit, e2e over loopback,
# the web UI in headless Chromium), then every quality gate of scripts/quality.sh: the whole suite
# under ASan+UBSan and the concurrency tests under TSan, every fuzz target briefly on its corpus,
# two replicas behind Debian's nginx, kill -9 / full and read-only data directory / a 60 s soak,
# the Docker image's runtime packages. `.ci/run` calls exactly this.
# Usage: scripts/test.sh [--quick]   (--quick: the ctest suites only)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh build
tests/browser/setup.sh  # chromium and playwright-core for the browser_ui test
ctest --test-dir build --output-on-failure -j"$(nproc)" --timeout 600
if [ "${1:-}" != "--quick" ]; then
  scripts/quality.sh
fi
