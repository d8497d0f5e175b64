#!/usr/bin/env bash
# Installs every build and test dependency of Sensable on Debian 12 (bookworm).
# Idempotent: packages already present are left alone, so re-running is cheap.
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake ninja-build ccache pkg-config
  # Vulkan: loader, headers, lavapipe (software ICD), validation layers, vulkaninfo
  libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers vulkan-tools
  # shader toolchain: GLSL -> SPIR-V, and the SPIR-V validator
  glslang-tools spirv-tools
  # libraries named by the design card
  libeigen3-dev libopencv-dev libglm-dev libtinygltf-dev libflann-dev libspdlog-dev catch2
  # CLI11: the sensable command line; nlohmann-json: benchmark reports
  libcli11-dev nlohmann-json3-dev libyaml-cpp-dev
  # the bundled real-world sequence (mbt/cube)
  visp-images-data
  # ViSP's model-based tracker, the baseline of `sensable bench track` (bench only;
  # the build goes on without it)
  libvisp-mbt-dev
)

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ "${#missing[@]}" -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages already installed"
  exit 0
fi

echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -q
"${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
