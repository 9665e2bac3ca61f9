#!/usr/bin/env bash
# Regenerates the figures and tables in docs/ that come from running vkscan:
# docs/rendering.md's options (from each command's --help) and, unless
# --options-only, docs/performance.md's benchmark tables (bench/run.sh)
# and time to the first image (bench/startup.py; alone with
# --startup-only). Each goes between its <!-- NAME:begin --> and
# <!-- NAME:end --> markers.
# The Python module's frames (bench/python_frames.py) too, alone with --python-only,
# the sequences (bench/sequence.py), alone with --sequence-only, and the point
# cloud (bench/points.py), alone with --points-only, and the radiosity stages
# (bench/radiosity.py), alone with --radiosity-only; the benchmark tables and
# options alone with --bench-only.
# Usage: bench/update_docs.sh [BUILD_DIR] [--options-only | --startup-only | --python-only | --sequence-only |
#                                          --points-only | --radiosity-only | --bench-only]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-$(mktemp -d)}

replace() { # FILE NAME CONTENT_FILE
  python3 - "$1" "$2" "$3" <<'PY'
import sys
path, name, content = sys.argv[1], sys.argv[2], open(sys.argv[3]).read()
text = open(path).read()
begin, end = f"<!-- {name}:begin -->", f"<!-- {name}:end -->"
i, j = text.index(begin) + len(begin), text.index(end)
open(path, "w").write(text[:i] + "\n" + content.rstrip("\n") + "\n" + text[j:])
PY
}

startup() {
  local table
  table=$(mktemp)
  /usr/bin/python3 bench/startup.py "$build" 3 > "$table"
  replace docs/performance.md startup "$table"
}
[ "${2:-}" = --startup-only ] && { startup; exit 0; }

python_frames() {
  local table
  table=$(mktemp)
  {
    echo "Machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'); $(date -u +%Y-%m-%d)"
    echo
    for aovs in color "color depth object"; do
      echo "- $(PYTHONPATH="$build/python" /usr/bin/python3 bench/python_frames.py "$build" scenes/bench/bunny.json 20 $aovs)"
    done
  } > "$table"
  replace docs/performance.md python "$table"
}
[ "${2:-}" = --python-only ] && { python_frames; exit 0; }

sequences() {
  local table
  table=$(mktemp)
  {
    echo "Machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'); $(date -u +%Y-%m-%d)"
    echo
    /usr/bin/python3 bench/sequence.py "$build" scenes/bench/bunny.json 48 3
    echo
    /usr/bin/python3 bench/sequence.py "$build" scenes/bench/bunny_shadows_texture.json 48 3
  } > "$table"
  replace docs/performance.md sequence "$table"
}
[ "${2:-}" = --sequence-only ] && { sequences; exit 0; }

points() {
  local table
  table=$(mktemp)
  {
    echo "Machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'); $(date -u +%Y-%m-%d)"
    echo
    /usr/bin/python3 bench/points.py "$build" 1000000 20
  } > "$table"
  replace docs/performance.md points "$table"
}
[ "${2:-}" = --points-only ] && { points; exit 0; }

radiosity() {
  local table
  table=$(mktemp)
  {
    echo "Machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'); $(date -u +%Y-%m-%d)"
    echo
    /usr/bin/python3 bench/radiosity.py "$build"
  } > "$table"
  replace docs/performance.md radiosity "$table"
}
[ "${2:-}" = --radiosity-only ] && { radiosity; exit 0; }

options=$(mktemp)
{
  echo "## Options"
  echo
  echo "Generated from each command's \`--help\` by \`bench/update_docs.sh\`."
  for cmd in render view radiosity bench diff devices; do
    echo
    echo "### vkscan $cmd"
    echo
    echo '```'
    "$build/vkscan" "$cmd" --help | sed "s|$build/vkscan|vkscan|"
    echo '```'
  done
} > "$options"
replace docs/rendering.md options "$options"
[ "${2:-}" = --options-only ] && exit 0

figures=$(mktemp)
{
  bench/run.sh "$build" 10
} > "$figures"
replace docs/performance.md bench "$figures"
[ "${2:-}" = --bench-only ] && exit 0
startup
python_frames
sequences
points
radiosity
