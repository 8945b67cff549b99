#!/usr/bin/env bash
# Installs every Debian 12 package graspd needs to build, test and run.
# Idempotent: apt-get skips what is already installed. Needs root (or sudo).
set -euo pipefail

packages=(
  # build tools
  build-essential cmake ninja-build pkg-config
  # middleware: Eclipse Cyclone DDS (C API + idlc)
  cyclonedds-dev cyclonedds-tools
  # graspd-fastdds-client (GRASPD_FASTDDS_CLIENT): Fast DDS 2.9 and its IDL generator (Java)
  libfastrtps-dev fastddsgen default-jre-headless
  # numerics, images, 3-D maps, planning, collision
  libeigen3-dev libopencv-dev liboctomap-dev libompl-dev libfcl-dev
  # nearest occupied voxels for the arm's collision checks (header-only k-d tree)
  libnanoflann-dev
  libboost-filesystem-dev libboost-system-dev
  # plumbing: logging, CLI, config, JSON, expected<T,E>
  libspdlog-dev libcli11-dev libyaml-cpp-dev nlohmann-json3-dev libexpected-dev
  # tests and benchmarks; clang's libFuzzer, ASan and UBSan runtimes for the fuzz preset (scripts/fuzz.sh)
  libgtest-dev libgmock-dev libbenchmark-dev clang libclang-rt-dev libomp-dev
  # simulation: ray casting for the depth camera, physics grasp trials (FCL is listed above)
  libembree-dev libsimbody-dev
  # object meshes from files (OBJ/STL/PLY) and their masses from URDF; TinyXML (urdfdom's own XML
  # parser) for the pybullet <contact> friction urdfdom does not read
  libassimp-dev liburdfdom-dev libtinyxml-dev
  # GP-net+: libtorch for graspd-train only (run under jemalloc), ONNX's protobuf classes to write
  # and read the models (the inference process runs them with OpenCV DNN)
  libtorch-dev libonnx-dev libprotobuf-dev libjemalloc2
  # the graspd .deb (cpack: dpkg-shlibdeps) and its package test (scripts/test-package.sh)
  dpkg-dev adduser procps
  # the network-namespace test of workers on other hosts (scripts/netns-lab.sh)
  iproute2
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi

SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
