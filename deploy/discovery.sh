#!/usr/bin/env bash
# Fast DDS discovery server for runs across machines without multicast: learner and actors are
# its clients (--discovery-server IP:PORT). Runs in the foreground; Ctrl-C stops it.
# Fast DDS 2.9 cannot secure a discovery server (that came in 2.10), so it runs only with
# --insecure, after a warning; secured runs across hosts discover through --peers instead.
# Usage: deploy/discovery.sh --insecure [--ip IP] [--port PORT]   (defaults: 0.0.0.0, 11811)
set -euo pipefail
IP=0.0.0.0 PORT=11811 INSECURE=0
while [ $# -gt 0 ]; do
  case "$1" in
    --ip) IP="${2:?--ip needs an address}"; shift 2 ;;
    --port) PORT="${2:?--port needs a number}"; shift 2 ;;
    --insecure) INSECURE=1; shift ;;
    -h|--help) sed -n '2,6p' "$0"; exit 0 ;;
    *) echo "discovery.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
source "$ROOT/deploy/secure_default.sh"
if [ "$INSECURE" -eq 0 ]; then
  echo "discovery.sh: Fast DDS 2.9 cannot secure a discovery server (secure discovery servers came" \
    "in 2.10), and runs across hosts are secured by default: discover through --peers" \
    "(deploy/learner.sh / actors.sh --peers IP,...), or start this with --insecure on a trusted network" >&2
  exit 2
fi
insecure_warning discovery.sh
command -v fastdds > /dev/null || { echo "discovery.sh: 'fastdds' not found (Debian package fastdds-tools; run deploy/bootstrap.sh)" >&2; exit 2; }
# Server id 0: the GUID prefix that copo_learner / copo_actor expect of their server.
exec fastdds discovery -i 0 -l "$IP" -p "$PORT"
