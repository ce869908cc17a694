#!/usr/bin/env bash
# Docker HEALTHCHECK: exit 0 when GET <path> on 127.0.0.1:<port> answers 200 within 2 s.
# Usage: healthcheck.sh [path=/healthz] [port=$MPSEQ_PORT or 8080]
# bash's /dev/tcp keeps curl (and its libraries) out of the image.
set -euo pipefail
path="${1:-/healthz}"
port="${2:-${MPSEQ_PORT:-8080}}"
exec 3<>"/dev/tcp/127.0.0.1/${port}"
printf 'GET %s HTTP/1.1\r\nHost: localhost\r\nConnection: close\r\n\r\n' "$path" >&3
IFS= read -r -t 2 status_line <&3
exec 3<&-
[[ "$status_line" == "HTTP/1."[01]" 200"* ]]
