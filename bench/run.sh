#!/usr/bin/env bash
# Runs `vkscan bench` on every scene under scenes/bench/ and prints the
# Markdown table the README's Performance section quotes, with the machine,
# the driver and the date. Usage: bench/run.sh [BUILD_DIR] [FRAMES]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
frames=${2:-10}
field() { sed -n "s/.*\"$1\":\([^,}\"]*\).*/\1/p" <<<"$2"; }
text() { sed -n "s/.*\"$1\":\"\([^\"]*\)\".*/\1/p" <<<"$2"; }
median() { sed -n "s/.*\"$1\":{\"median\":\([^,]*\).*/\1/p" <<<"$2"; }
first=1
for scene in scenes/bench/*.json; do
  json=$("$build/vkscan" bench "$scene" --frames "$frames" --json)
  if [ $first = 1 ]; then
    echo "Machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'); device: $(text device "$json"); driver: $(text driver "$json"); $(date -u +%Y-%m-%d)"
    echo
    echo "| scene | size | triangles | compute ms | graphics ms | ratio | host ms | image match | bytes/pixel |"
    echo "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"
    first=0
  fi
  printf "| %s | %sx%s | %s | %.1f | %.1f | %.2f | %.1f | %.4f | %s |\n" "$(basename "$scene" .json)" \
    "$(field width "$json")" "$(field height "$json")" "$(field triangles "$json")" "$(median compute_ms "$json")" \
    "$(median baseline_ms "$json")" "$(field ratio "$json")" "$(median host_ms "$json")" \
    "$(field image_match "$json")" "$(field bytes_per_pixel "$json")"
done
