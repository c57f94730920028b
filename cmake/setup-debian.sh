#!/usr/bin/env bash
# Installs every Debian 12 package that mvr's build, tests and demo need.
# Idempotent: does nothing (no apt-get at all) when every package is already present.
# Works as root on a fresh machine; uses sudo when run as another user.
set -euo pipefail

PACKAGES=(
  # toolchain
  build-essential cmake ninja-build pkg-config git ca-certificates
  # Qt 6 (widgets, OpenGL widgets, moc/uic/rcc)
  qt6-base-dev qt6-base-dev-tools libqt6opengl6-dev
  # GL: headers, OSMesa, EGL, Mesa's llvmpipe driver (the build needs EGL or OSMesa, and uses both)
  libgl-dev libegl-dev libegl1-mesa-dev libosmesa6-dev libgl1-mesa-dri
  # maths and neighbour search
  libglm-dev libhnswlib-dev libfaiss-dev libopenblas-dev libflann-dev liblz4-dev
  # tests (the benchmarks are mvr's own harness: `mvr bench`, `mvr bench-full`)
  libgtest-dev libgmock-dev
  # the fuzz suite (tests/fuzz: clang's libFuzzer, ASan, UBSan, LSan runtimes) and its bzip2 seeds
  clang-14 libclang-rt-14-dev
  # JSON, CLI, PNG, compression, volume formats (NIfTI via nifticlib, NRRD via teem)
  nlohmann-json3-dev libcli11-dev libpng-dev zlib1g-dev libbz2-dev libnifti2-dev libteem-dev
  # GUI tests under a virtual X server
  xvfb xauth
  # datasets-scripts/ (Python venv) and the real test data shipped by Debian
  python3 python3-venv python3-pip
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup-debian: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "setup-debian: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "setup-debian: done"
