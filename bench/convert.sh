#!/bin/sh
# bench/convert.sh ENVMAP [BENCH_RESAMPLE]: issue 3's convert targets on a
# 4096x2048 half ZIP latlong that envmap makes from tests/data/city.exr
# (best of 3 for every timing):
#   1. latlong -> hcross face 1024 EXR, area: >= 10x faster than
#      `exrenvmap -li -c -w 1024`, with equal or better quality (tone-mapped
#      PSNR of each against the input, compared by envmap diff)
#   2. that conversion's total <= 1.3x reading the input plus writing the
#      output alone
#   3. the resample phase alone >= 50 M output texels/s with bilinear
#   4. peak memory <= input + output + 50% (float RGBA)
set -eu
top=$(cd "$(dirname "$0")/.." && pwd)
bin=$(cd "$(dirname "${1:-./envmap}")" && pwd)/$(basename "${1:-./envmap}")
rs=${2:-$top/build/bench/bench_resample}
case $rs in /*) ;; *) rs=$(pwd)/$rs ;; esac
[ -x "$rs" ] || { echo "bench/convert.sh: build $rs first (make bench)" >&2; exit 2; }
src=${BENCH_SOURCE:-$top/tests/data/city.exr}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cd "$dir"

. "$top/bench/timing.sh"

"$bin" convert "$src" -o in.exr --to latlong --size 2048 --filter bilinear \
	--compression zip --quiet
# exrenvmap reads OpenEXR's own latlong convention (the envmap attribute)
"$bin" convert in.exr -o in-exr.exr --to exr-latlong --filter nearest --quiet
echo "input: 4096x2048 half zip latlong, $(du -k in.exr | cut -f1) KiB"

t_ref=$(wall exrenvmap -li -c -w 1024 in-exr.exr ref-cube.exr)
q_ref=$("$bin" diff ref-cube.exr in-exr.exr | sed -n 2p)
"$bin" convert in-exr.exr -o ours-cube.exr --to exr-cube --size 1024 --quiet
q_ours=$("$bin" diff ours-cube.exr in-exr.exr | sed -n 2p)

wall "$bin" convert in.exr -o cross.exr --to hcross --size 1024 >/dev/null # warm-up
a=$(wall "$bin" convert in.exr -o cross.exr --to hcross --size 1024)
b=$(wall "$bin" convert in.exr -o cross.exr --to hcross --size 1024)
c=$(wall "$bin" convert in.exr -o cross.exr --to hcross --size 1024)
t_ours=$(best "$a" "$b" "$c")
mem=$("$bin" convert in.exr -o cross.exr --to hcross --size 1024 --stats 2>&1 |
	sed -n 's/.*peak memory \([0-9]*\) MiB.*/\1/p')

reads=""; writes=""
for i in 1 2 3; do
	out=$("$rs" in.exr hcross 1024 area 1 alone.exr)
	reads="$reads $(echo "$out" | sed -n 's/^read alone \([0-9.]*\) s$/\1/p')"
	writes="$writes $(echo "$out" | sed -n 's/^write alone \([0-9.]*\) s$/\1/p')"
done
# shellcheck disable=SC2086
t_read=$(best $reads)
# shellcheck disable=SC2086
t_write=$(best $writes)
bil=$("$rs" in.exr hcross 1024 bilinear 3 | head -1)
area=$("$rs" in.exr hcross 1024 area 3 | head -1)

awk -v ref="$t_ref" -v ours="$t_ours" -v r="$t_read" -v w="$t_write" -v mem="$mem" \
    -v qr="$q_ref" -v qo="$q_ours" -v bil="$bil" -v area="$area" 'BEGIN {
	printf "1. exrenvmap -li -c -w 1024: %.2f s; envmap convert --to hcross --size 1024: %.2f s: %.1fx faster (target 10x)\n", ref, ours, ref / ours
	printf "   quality against the input: exrenvmap %s\n", qr
	printf "                              envmap    %s\n", qo
	printf "2. read alone %.3f s + write alone %.3f s = %.3f s; convert %.3f s = %.2fx of it (target <= 1.3x)\n", r, w, r + w, ours, ours / (r + w)
	printf "3. %s (target >= 50 M texels/s with bilinear)\n   %s\n", bil, area
	budget = (4096 * 2048 + 4096 * 3072) * 16 * 1.5 / 1048576
	printf "4. peak memory %d MiB; input + output + 50%% = %.0f MiB as float RGBA\n", mem, budget
}'
