#!/usr/bin/env bash
# Installs gaitspace's Debian 12 dependencies and builds the release preset into build/, with
# the Python module (build/python).
# Usage: ./scripts/setup.sh            (as root, or with sudo available)
#        GAITSPACE_SKIP_APT=1 ./scripts/setup.sh   (dependencies already installed)
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake pkg-config
  libmujoco-dev libqhull-dev libeigen3-dev libceres-dev libglfw3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev nlohmann-json3-dev libtomlplusplus-dev libfmt-dev libtbb-dev
  # rendering and the viewer (issue 6): headless EGL, PNG, Dear ImGui; Xvfb for the viewer
  # tests; ffmpeg (the program) for video output, ~160 MB installed.
  libegl-dev libgl1-mesa-dev libgl1-mesa-dri liblodepng-dev libimgui-dev xvfb xauth ffmpeg
  # the viewer test drags a slider with the mouse
  xdotool
  # sweep plots: PNG (lodepng, above) and their text (stb_easy_font)
  libstb-dev
  # the HTML report's test loads it in headless Chromium
  chromium
  # the Python module (GAITSPACE_PYTHON, below) and its pytest
  pybind11-dev python3-dev python3-numpy python3-pytest
  # the glTF test runs the Khronos validator (npm: gltf-validator, below)
  nodejs
)

if [[ "${GAITSPACE_SKIP_APT:-0}" != 1 ]]; then
  sudo=""
  if [[ $(id -u) != 0 ]]; then sudo="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${packages[@]}" >/dev/null
fi

# The Khronos glTF validator for ctest gltf.validator, pinned by tests/gltf/package-lock.json.
npm ci --prefix tests/gltf --no-audit --no-fund --silent

cmake --preset release -DGAITSPACE_PYTHON=ON >/dev/null
cmake --build --preset release -j "$(nproc)"
