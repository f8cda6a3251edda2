#!/usr/bin/env bash
# Installs every Debian package that building, testing and running sotbench needs.
# Idempotent; run as root on a fresh Debian 12 machine (CI does exactly this).
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config ccache
  libeigen3-dev          # geometry core (transforms, quaternions)
  nlohmann-json3-dev     # small JSON (configs, reports, masks)
  libsimdjson-dev        # multi-GB nuScenes tables at GB/s
  libopencv-dev          # JPEG images, mask rendering, plots
  libboost-dev           # Boost.Geometry (BEV polygon overlap)
  libcli11-dev           # the sotbench command line
  libtbb-dev             # deterministic parallel loops
  libgtest-dev libgmock-dev
  libbenchmark-dev
  zlib1g-dev             # inflate and CRC-32: the integrity check of torch's weights and checkpoints (src/core/zip_checksums.hpp)
  clang libclang-rt-14-dev   # libFuzzer targets (scripts/fuzz.sh)
  libtorch-dev           # learned trackers p2p-lite / m2track-lite and `sotbench train` (CPU, optional: -DSOTBENCH_TORCH=OFF)
  libopenblas0-pthread   # libtorch's BLAS: without it libblas.so.3 is the reference BLAS, 6x slower; the threaded build, asked for one thread per call, as it takes concurrent callers (src/trackers/learned/nets.cpp)
  pybind11-dev python3-dev   # the Python module `sotbench` (src/python; optional: -DSOTBENCH_PYTHON=OFF)
  python3-venv python3-pip python3-setuptools python3-wheel   # test: `pip install ./src/python` into a venv, offline
  python3-numpy          # the Python module's arrays; test: `sotbench cues --export mvp` files load with np.load
  python3-torch          # test: scripts/external_client_torch.py (18 packages, 139 MB beyond libtorch1.13; skipped without it)
  python3-pytest         # test: scripts/claims.py over hand-made reports (tests/scripts, ctest scripts.claims)
  time                   # scripts/bench.sh: /usr/bin/time -v (wall, CPU, peak RSS of the whole runs)
  slurm-wlm munge        # test: `sotbench slurm` against a one-machine Slurm cluster (tests/slurm/slurm_test.sh; skipped without them)
  shellcheck             # test: scripts/*.sh are shellcheck-clean (tests/cli/scripts_test.cpp; skipped without it)
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages already installed"
  exit 0
fi
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "setup: installed ${missing[*]}"
