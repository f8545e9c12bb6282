#!/usr/bin/env bash
# Regenerates data/walk_<style>.bvh with the procedural walker: 4 strides at 60 fps each.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=build/bin/gaitspace
for style in $("$bin" synth --list-styles); do
  "$bin" synth --style "$style" --cycles 4 --fps 60 -o "data/walk_${style}.bvh"
  echo "data/walk_${style}.bvh"
done
