#!/usr/bin/env bash
# Renders every scenes/ file and bench scene (the picture, and the depth and
# ids AOVs) and prints one SHA-256 per output, so that a restructuring can be
# shown to leave every image the same bit for bit: run it before and after and
# diff the two lists. Usage: bench/image_hashes.sh [BUILD_DIR] > hashes.txt
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-$(mktemp -d)}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
render() { # NAME ARGS...
  local name=$1; shift
  "$build/vkscan" render "$@" -o "$out/$name.png" \
    --aov "depth=$out/$name.depth.pfm" "ids=$out/$name.ids.png" > /dev/null
  for f in "$out/$name.png" "$out/$name.depth.pfm" "$out/$name.ids.png"; do
    echo "$(sha256sum < "$f" | cut -c1-16)  ${f#"$out/"}"
  done
}
for scene in scenes/*.json; do
  name=$(basename "$scene" .json)
  # An animated scene is a sequence: its first frame alone (its name then needs no {frame}).
  first=()
  grep -q '"animation"' "$scene" && first=(--frames 0:1)
  render "$name" "$scene" "${first[@]}"
  render "$name.cpu" "$scene" --backend cpu --width 320 --height 180 "${first[@]}"
done
for mode in lines hidden overlay; do
  render "wireframe.$mode" scenes/wireframe.json --wireframe "$mode"
done
render textured.aniso scenes/textured.json --texture-filter anisotropic
render default.obj scenes/default.obj
for scene in scenes/bench/*.json; do
  render "bench.$(basename "$scene" .json)" "$scene"
done
for solver in shooting gauss-seidel; do
  "$build/vkscan" radiosity scenes/cornell.json --solver "$solver" --hemicube 64 \
    --width 200 --height 200 -o "$out/radiosity.$solver.png" \
    --export-patches "$out/radiosity.$solver.csv" > /dev/null
  for f in "$out/radiosity.$solver.png" "$out/radiosity.$solver.csv"; do
    echo "$(sha256sum < "$f" | cut -c1-16)  ${f#"$out/"}"
  done
done
