#!/usr/bin/env bash
# Sets up (Debian packages, build) and serves mpseq with the tic-tac-toe example preloaded.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh build
exec build/mpseq serve --host "${MPSEQ_HOST:-127.0.0.1}" --port "${MPSEQ_PORT:-8080}" \
  --data-dir "${MPSEQ_DATA_DIR:-./data}" --preload examples/tictactoe "$@"
