#!/usr/bin/env bash
# Installs the Debian bookworm packages that vkhair needs to build and test.
# Idempotent: packages already installed are skipped. When not run as root and
# something is missing, prints the apt-get line to run and exits non-zero.
set -euo pipefail

packages=(
  build-essential cmake pkg-config ninja-build
  libgtest-dev libgmock-dev googletest libbenchmark-dev
  libopenexr-dev libstb-dev openimageio-tools
  libjsoncpp-dev zlib1g-dev libcli11-dev libglm-dev
  libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers vulkan-tools
  glslc glslang-tools spirv-tools
  libglfw3-dev libtinygltf-dev libimgui-dev libmeshoptimizer-dev xvfb xauth
  libembree-dev libopenvdb-dev libboost-iostreams-dev
  clang-format-14 git
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

line="apt-get install -y --no-install-recommends ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps: missing packages: ${missing[*]}" >&2
  echo "install-deps: run as root:  apt-get update && $line" >&2
  exit 1
fi

echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
$line
