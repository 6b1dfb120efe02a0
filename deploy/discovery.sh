#!/usr/bin/env bash
# Fast DDS discovery server for runs across machines without multicast: learner and actors are
# its clients (--discovery-server IP:PORT). Runs in the foreground; Ctrl-C stops it.
# Usage: deploy/discovery.sh [--ip IP] [--port PORT]   (defaults: 0.0.0.0, 11811)
set -euo pipefail
IP=0.0.0.0 PORT=11811
while [ $# -gt 0 ]; do
  case "$1" in
    --ip) IP="${2:?--ip needs an address}"; shift 2 ;;
    --port) PORT="${2:?--port needs a number}"; shift 2 ;;
    -h|--help) sed -n '2,4p' "$0"; exit 0 ;;
    *) echo "discovery.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
command -v fastdds > /dev/null || { echo "discovery.sh: 'fastdds' not found (Debian package fastdds-tools; run deploy/bootstrap.sh)" >&2; exit 2; }
# Server id 0: the GUID prefix that copo_learner / copo_actor expect of their server.
exec fastdds discovery -i 0 -l "$IP" -p "$PORT"
