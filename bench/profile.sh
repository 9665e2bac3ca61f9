#!/usr/bin/env bash
# Where lavapipe spends a kernel's time, instruction by instruction. lavapipe
# JIT-compiles each kernel into anonymous memory, so perf sees no symbols:
# this samples a running `vkscan bench`, copies the JIT code out of the
# process (gdb), disassembles it (objdump) and prints, per compiled function,
# its share of the samples and its instruction count. The big functions are the
# kernels' bodies, the small ones called from them the texel-fetch helpers (one
# per texel binding). An annotated listing per region stays in OUT_DIR.
# Needs perf (linux-perf), gdb, binutils and python3; not part of the build or
# the tests. Usage: bench/profile.sh SCENE [BUILD_DIR] [SECONDS] [OUT_DIR] [-- BENCH OPTIONS]
set -euo pipefail
cd "$(dirname "$0")/.."
scene=${1:?usage: bench/profile.sh SCENE [BUILD_DIR] [SECONDS] [OUT_DIR] [-- BENCH OPTIONS]}
shift
build=build seconds=3 out=$(mktemp -d)
[ $# -gt 0 ] && [ "$1" != "--" ] && build=$1 && shift
[ $# -gt 0 ] && [ "$1" != "--" ] && seconds=$1 && shift
[ $# -gt 0 ] && [ "$1" != "--" ] && out=$1 && shift
[ $# -gt 0 ] && [ "$1" = "--" ] && shift
for tool in perf gdb objdump python3; do
  command -v $tool > /dev/null || { echo "bench/profile.sh: $tool not found" >&2; exit 1; }
done
mkdir -p "$out"

# Enough frames to outlast the sampling; killed once the code is copied out.
# bench times its host stages over the same frames first, so the sampling
# starts once the kernels' code is mapped (up to two minutes).
"$build/vkscan" bench "$scene" --frames 3000 --baseline none "$@" > "$out/bench.txt" 2>&1 &
pid=$!
trap 'kill $pid 2> /dev/null || true' EXIT
jit_mapped() {
  gdb -p $pid -batch -ex "info proc mappings" 2> /dev/null | awk '$5 == "r-xp" && NF == 5 {found = 1} END {exit !found}'
}
for _ in $(seq 120); do
  kill -0 $pid 2> /dev/null || { cat "$out/bench.txt" >&2; exit 1; }
  jit_mapped && break
  sleep 1
done
sleep 1  # past the warm-up frames
perf record -F 4999 -p $pid -o "$out/perf.data" -- sleep "$seconds" > /dev/null 2>&1
gdb -p $pid -batch -ex "info proc mappings" > "$out/maps.txt" 2> /dev/null
dumps=()
while read -r start end; do
  dumps+=(-ex "dump binary memory $out/jit_$start.bin $start $end")
done < <(awk '$5 == "r-xp" && NF == 5 {print $1, $2}' "$out/maps.txt")  # executable, no file
[ ${#dumps[@]} -gt 0 ] || { echo "bench/profile.sh: no JIT code found" >&2; exit 1; }
gdb -p $pid -batch "${dumps[@]}" > /dev/null 2>&1
kill $pid 2> /dev/null || true
perf script -i "$out/perf.data" -F ip 2> /dev/null > "$out/ips.txt"
for bin in "$out"/jit_*.bin; do
  start=$(basename "$bin" .bin); start=${start#jit_}
  objdump -D -b binary -mi386:x86-64 --adjust-vma="$start" "$bin" > "${bin%.bin}.asm"
done

python3 - "$out" "$scene" <<'EOF'
import collections, glob, re, sys
out, scene = sys.argv[1], sys.argv[2]
samples = collections.Counter(int(line, 16) for line in open(f"{out}/ips.txt") if line.strip())
total = sum(samples.values())
print(f"{scene}: {total} samples, {out}")
print(f"{'function':>18} {'instructions':>12} {'samples':>8}")
for asm in sorted(glob.glob(f"{out}/jit_*.asm")):
    rows = [(int(m[1], 16), m[2]) for m in (re.match(r"\s*([0-9a-f]+):\s+(?:[0-9a-f]{2} )+\s*(.*)", l) for l in open(asm)) if m]
    with open(asm.replace(".asm", ".annotated"), "w") as f:
        for addr, text in rows: f.write(f"{samples[addr]:7d} {addr:x} {text}\n")
    # Functions end at a ret; the padding between them has no samples.
    begin, count, n = None, 0, 0
    for addr, text in rows:
        begin = addr if begin is None else begin
        count += samples[addr]; n += 1
        if text.startswith("ret"):
            if count > total / 200: print(f"{begin:18x} {n:12d} {100 * count / total:7.1f}%")
            begin, count, n = None, 0, 0
EOF
