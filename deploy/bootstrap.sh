#!/usr/bin/env bash
# Installs every Debian package the project needs, and nothing else. Idempotent: when all are
# present it does nothing; otherwise it runs `apt-get update` once and installs what is missing.
set -euo pipefail

PACKAGES=(
  cmake g++ make pkg-config       # toolchain
  libbullet-dev                   # vehicle physics
  libeigen3-dev                   # linear algebra
  libdnnl-dev                     # oneDNN: the learner's matmuls (fp32 / bf16, kernels chosen at run time)
  libspdlog-dev                   # logging
  libcli11-dev                    # command-line flags
  libcairo2-dev                   # top-down pictures (PNG)
  libprotobuf-dev protobuf-compiler  # experiment configs and checkpoints
  libfastrtps-dev fastddsgen fastdds-tools  # DDS transport between actors and the learner
  libgtest-dev libbenchmark-dev   # tests and benchmarks
  zlib1g-dev                      # copo_replay: gzipped MetaDrive traces (tests/fidelity)
  ffmpeg                          # copo_render --video: encodes the frames into an MP4
  iproute2                        # tests/multihost_test.sh: network namespaces as hosts
  clang libclang-rt-14-dev        # deploy/fuzz.sh: libFuzzer targets (tests/fuzz)
  python3-dev python3-numpy pybind11-dev python3-pybind11 python3-pytest  # the Python package copo_sdp
  slurm-wlm munge                 # deploy/slurm/ and tests/slurm_test.sh (a one-node cluster)
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then SUDO="sudo"; else
    echo "bootstrap: missing packages (${missing[*]}) and not root; install them or run as root" >&2
    exit 1
  fi
fi
echo "bootstrap: installing ${missing[*]}" >&2
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
