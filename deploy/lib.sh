# What the deploy scripts share. Sourced by those of deploy/, deploy/campaign/ and deploy/slurm/,
# each from its own location: source "$(dirname "${BASH_SOURCE[0]}")/lib.sh" in deploy/,
# source "$(dirname "${BASH_SOURCE[0]}")/../lib.sh" in deploy/campaign/ and deploy/slurm/.
#   ROOT   the repository root, the folder above the deploy/ that holds this file (in a frozen
#          copy, deploy/campaign/campaign_lanes.sh, the copy's root)
#   BUILD  the build directory: $COPO_BUILD_DIR, else ROOT/build
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${COPO_BUILD_DIR:-$ROOT/build}"
