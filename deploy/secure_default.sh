# Sourced by learner.sh, actors.sh and discovery.sh: DDS Security is on across hosts unless
# --insecure is given. secure_default NAME INSECURE SECURE_DIR MAKE DISCOVERY: sets SECURE_ARGS;
# with MAKE=1 the material is created when missing (the learner's host), else it must be there;
# DISCOVERY=1 (a discovery server) needs --insecure.
# The default directory is deploy/security/run, or $COPO_SECURE_DIR when set.
insecure_warning() {
  echo "$1: WARNING: --insecure: DDS Security is off. Any machine that can reach this host's DDS" \
    "ports can discover the run, read its policies, and (posing as an actor with the run id and" \
    "config digest that heartbeats carry in clear) have forged fragments trained on. Use it only" \
    "on a network you trust." >&2
}
secure_default() {
  local name="$1" insecure="$2" dir="$3" make="$4" discovery="$5"
  SECURE_ARGS=()
  if [ "$discovery" -eq 1 ] && [ "$insecure" -eq 0 ]; then
    echo "$name: a discovery server cannot be secured with Fast DDS 2.9 (secure discovery servers" \
      "came in 2.10): use --peers for a secured run, or add --insecure on a trusted network" >&2
    exit 2
  fi
  if [ "$insecure" -eq 1 ]; then
    [ -z "$dir" ] || { echo "$name: --secure and --insecure contradict each other" >&2; exit 2; }
    insecure_warning "$name"
    return
  fi
  dir="${dir:-${COPO_SECURE_DIR:-$ROOT/deploy/security/run}}"
  if [ ! -e "$dir/ca_cert.pem" ]; then
    if [ "$make" -eq 1 ]; then
      bash "$ROOT/deploy/security/make_certs.sh" "$dir" >&2 || exit 1
      echo "$name: made the DDS Security material in $dir; copy that directory to every actor host" \
        "(the same path, or pass --secure DIR there); ca_key.pem need not leave this host" >&2
    else
      echo "$name: no DDS Security material in $dir. Copy the directory that deploy/learner.sh made" \
        "on the learner's host (deploy/security/run there), pass --secure DIR, or --insecure on a" \
        "trusted network" >&2
      exit 2
    fi
  fi
  SECURE_ARGS=(--secure "$dir")
}
