#!/usr/bin/env bash
# The GPU check, for a machine with a real Vulkan GPU (minutes): builds with
# the system's Vulkan driver for the tests, runs the GPU tests on it, then
# `vkscan devices` and docs/performance.md's benchmark table (bench/run.sh) on the GPU
# next to the graphics pipeline. Usage: bench/gpu.sh [FRAMES]
set -euo pipefail
cd "$(dirname "$0")/.."
frames=${1:-20}
cmake -S . -B build-gpu -G Ninja -DVKSCAN_TEST_ICD= > /dev/null
cmake --build build-gpu
build-gpu/vkscan devices
ctest --test-dir build-gpu --output-on-failure -R 'Gpu|Peer|Textures|Shadows|Lines|Radiosity'
bench/run.sh build-gpu "$frames"
