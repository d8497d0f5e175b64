#!/usr/bin/env bash
# Installs every build and test dependency of Sensable on Debian 12 (bookworm).
# Idempotent: packages already present are left alone, so re-running is cheap.
#
# The Vulkan software driver (lavapipe, in mesa-vulkan-drivers) comes from
# bookworm-backports when that suite can be reached: Mesa 25 compiles our compute
# passes to code up to twice as fast as bookworm's Mesa 22.3. Nothing else is taken
# from backports. The backports stanza reuses the mirror that already serves
# bookworm on this machine, so a local mirror keeps working.
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake ninja-build ccache pkg-config
  # clang and its libFuzzer runtime: the parser fuzzers (tools/fuzz.sh, CI's short runs)
  clang libclang-rt-dev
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

# The Mesa major version the driver must have to count as the backports one.
mesa_min_major=25
backports_file=/etc/apt/sources.list.d/sensable-bookworm-backports.sources

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive

installed() {
  dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"
}

mesa_major() {
  dpkg-query -W -f='${Version}' mesa-vulkan-drivers 2>/dev/null | sed -E 's/^([0-9]+:)?([0-9]+).*/\2/'
}

# The URI that serves the bookworm suite here: from a deb822 stanza whose Suites
# name bookworm, else from a one-line `deb` entry of sources.list.
bookworm_mirror() {
  local f
  for f in /etc/apt/sources.list.d/*.sources; do
    [ -e "$f" ] || continue
    awk '
      /^[[:space:]]*$/ { if (suite && uri) { print uri; exit } suite = 0; uri = ""; next }
      tolower($1) == "uris:" { uri = $2 }
      tolower($1) == "suites:" { for (i = 2; i <= NF; i++) if ($i == "bookworm") suite = 1 }
      END { if (suite && uri) print uri }
    ' "$f" | head -n 1
  done | head -n 1 | grep . && return 0
  if [ -f /etc/apt/sources.list ]; then
    awk '$1 == "deb" { for (i = 2; i <= NF; i++) if ($i ~ /^(https?|file|ftp):/ && $(i + 1) == "bookworm") { print $i; exit } }' \
      /etc/apt/sources.list | head -n 1 | grep . && return 0
  fi
  return 1
}

add_backports_suite() {
  [ -f "$backports_file" ] && return 0
  local uri
  if ! uri=$(bookworm_mirror); then
    echo "setup: no apt source serves bookworm here, so bookworm-backports is not added; using the stable Mesa driver"
    return 1
  fi
  printf 'Types: deb\nURIs: %s\nSuites: bookworm-backports\nComponents: main\nSigned-By: /usr/share/keyrings/debian-archive-keyring.gpg\n' \
    "$uri" | "${sudo_cmd[@]}" tee "$backports_file" >/dev/null
  echo "setup: added bookworm-backports from $uri ($backports_file)"
}

missing=()
for p in "${packages[@]}"; do
  installed "$p" || missing+=("$p")
done

driver_current=0
if installed mesa-vulkan-drivers && [ "$(mesa_major)" -ge "$mesa_min_major" ] 2>/dev/null; then
  driver_current=1
fi

if [ "${#missing[@]}" -eq 0 ] && [ "$driver_current" -eq 1 ]; then
  echo "setup: all ${#packages[@]} packages already installed (mesa-vulkan-drivers $(dpkg-query -W -f='${Version}' mesa-vulkan-drivers))"
  exit 0
fi

use_backports=0
if [ "$driver_current" -eq 0 ] && add_backports_suite; then use_backports=1; fi

if ! "${sudo_cmd[@]}" apt-get update -q; then
  if [ "$use_backports" -eq 1 ]; then
    echo "setup: bookworm-backports could not be reached; using the stable Mesa driver"
    "${sudo_cmd[@]}" rm -f "$backports_file"
    use_backports=0
  fi
  "${sudo_cmd[@]}" apt-get update -q
fi
if [ "$use_backports" -eq 1 ]; then  # the driver comes from backports alone, below
  rest=()
  for p in "${missing[@]}"; do [ "$p" = mesa-vulkan-drivers ] || rest+=("$p"); done
  missing=("${rest[@]+"${rest[@]}"}")
fi
if [ "${#missing[@]}" -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
if [ "$use_backports" -eq 1 ]; then
  # mesa-vulkan-drivers pulls its own libdrm and LLVM from the same suite.
  if "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends -t bookworm-backports mesa-vulkan-drivers; then
    echo "setup: mesa-vulkan-drivers $(dpkg-query -W -f='${Version}' mesa-vulkan-drivers) from bookworm-backports"
  else
    echo "setup: bookworm-backports could not be reached; using the stable Mesa driver"
    installed mesa-vulkan-drivers || "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends mesa-vulkan-drivers
  fi
fi
