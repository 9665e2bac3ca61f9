#!/usr/bin/env bash
# Runs `vkscan bench` on every scene under scenes/bench/ and prints the
# Markdown tables docs/performance.md quotes, with the machine,
# the driver and the date: one row per scene (the graphics baseline side by
# side where it can draw the scene), then the scaling figures. Usage:
# bench/run.sh [BUILD_DIR] [FRAMES]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
frames=${2:-10}
field() { sed -n "s/.*\"$1\":\([^,}\"]*\).*/\1/p" <<<"$2"; }
text() { sed -n "s/.*\"$1\":\"\([^\"]*\)\".*/\1/p" <<<"$2"; }
median() { sed -n "s/.*\"$1\":{\"median\":\([^,]*\).*/\1/p" <<<"$2"; }
bench() { "$build/vkscan" bench "$@" --frames "$frames" --json; }

first=1
row() {  # SCENE_NAME JSON
  local json=$2
  if [ $first = 1 ]; then
    echo "Machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'); device: $(text device "$json"); driver: $(text driver "$json"); $(date -u +%Y-%m-%d)"
    echo
    echo "| scene | size | triangles | compute ms | graphics ms | ratio | host ms | host share | end to end | image match | within 8/255 | bytes/pixel |"
    echo "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
    first=0
  fi
  local graphics="-" ratio="-" match="-" match_8="-" end_to_end="-"
  if [ -n "$(median baseline_ms "$json")" ]; then
    graphics=$(printf %.1f "$(median baseline_ms "$json")"); ratio=$(printf %.2f "$(field ratio "$json")")
    end_to_end=$(printf %.2f "$(field end_to_end_ratio "$json")")
    match=$(printf %.4f "$(field image_match "$json")")
    match_8=$(printf %.4f "$(field image_match_within_8 "$json")")
  fi
  printf "| %s | %sx%s | %s | %.1f | %s | %s | %.1f | %.0f%% | %s | %s | %s | %.1f |\n" "$1" \
    "$(field width "$json")" "$(field height "$json")" "$(field triangles "$json")" "$(median compute_ms "$json")" \
    "$graphics" "$ratio" "$(median host_ms "$json")" "$(awk "BEGIN{print 100*$(field host_share "$json")}")" \
    "$end_to_end" "$match" "$match_8" "$(field bytes_per_pixel "$json")"
}

declare -A ms tris px
for scene in scenes/bench/*.json; do
  name=$(basename "$scene" .json)
  json=$(bench "$scene" --baseline graphics)
  row "$name" "$json"
  ms[$name]=$(median compute_ms "$json"); tris[$name]=$(field triangles "$json")
  px[$name]=$(( $(field width "$json") * $(field height "$json") ))
done
# The gallery's showcase at its own size: three lights casting shadows (eight maps).
row "showcase (scenes/)" "$(bench scenes/showcase.json --baseline graphics)"
# The large triangles at 1080p, for the time per pixel.
json=$(bench scenes/bench/cornell4k.json --width 1920 --height 1080 --baseline none)
row "cornell4k at 1080p" "$json"
ms[cornell1080]=$(median compute_ms "$json"); px[cornell1080]=$((1920 * 1080))

echo
echo "| scaling | small | large | per unit, large / small |"
echo "| --- | --- | --- | --- |"
awk -v a="${ms[hundredk]}" -v na="${tris[hundredk]}" -v b="${ms[million]}" -v nb="${tris[million]}" 'BEGIN {
  printf "| time per triangle, 1080p | %.1f ms / %d = %.1f ns | %.1f ms / %d = %.1f ns | %.2f |\n", a, na, 1e6*a/na, b, nb, 1e6*b/nb, (b/nb)/(a/na) }'
awk -v a="${ms[cornell1080]}" -v na="${px[cornell1080]}" -v b="${ms[cornell4k]}" -v nb="${px[cornell4k]}" 'BEGIN {
  printf "| time per pixel, Cornell box | %.1f ms / %d = %.1f ns | %.1f ms / %d = %.1f ns | %.2f |\n", a, na, 1e6*a/na, b, nb, 1e6*b/nb, (b/nb)/(a/na) }'
