#!/usr/bin/env bash
# Sets up (Debian packages, build) and runs every test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh build
tests/browser/setup.sh  # chromium and playwright-core for the browser_ui test
ctest --test-dir build --output-on-failure -j"$(nproc)" --timeout 600
