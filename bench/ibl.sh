#!/bin/sh
# bench/ibl.sh ENVMAP [BENCH_IBL]: issue 10's prefilter targets, on a
# 2048x1024 latlong that envmap makes from tests/data/city.exr (bilinear
# upsampling; a sun 30000 times the mean). Best of 3 for every timing
# (other work shares the machine), whole processes:
#   1. the GGX chain 1024 -> 16 (7 levels, one hcross EXR a level): <= 5 s
#   2. a 256-face 9-level chain, envmap against cmft's `--filter radiance
#      --lightingModel blinnbrdf` on the same input, side by side:
#      >= 20x faster
#   3. accuracy: every level of the 256-face chain, the irradiance and
#      3- and 5-band SH irradiance against the brute-force integral over
#      every input texel at 2000 random directions (bench_ibl)
# cmft is built from ../shared/peers/cmft into build/bench (never
# committed).
set -eu
top=$(cd "$(dirname "$0")/.." && pwd)
bin=$(cd "$(dirname "${1:-./envmap}")" && pwd)/$(basename "${1:-./envmap}")
acc=${2:-$top/build/bench/bench_ibl}
case $acc in /*) ;; *) acc=$(pwd)/$acc ;; esac
[ -x "$acc" ] || make -s -C "$top" "${acc#"$top"/}" >/dev/null
cmft=$top/build/bench/cmft
. "$top/bench/timing.sh"
peers=${CMFT_PEER:-$(shared_dir)/peers/cmft}
if [ ! -x "$cmft" ] && [ -x "$peers/build.sh" ]; then
	mkdir -p "$top/build/bench"
	sh "$peers/build.sh" "$cmft"
fi
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cd "$dir"


"$bin" convert "$top/tests/data/city.exr" -o in.exr --to latlong --size 1024 \
	--filter bilinear --float --quiet
"$bin" convert in.exr -o in.hdr --to latlong --quiet
echo "input: 2048x1024 latlong from city.exr; $(nproc) cores; best of 3"

t=$(best3 "$bin" prefilter in.exr -o 'chain_%m.exr' --to hcross --size 1024 --mips --levels 7)
echo "GGX chain 1024 -> 16 (7 levels, EXR per level): $t s (goal <= 5 s)"
"$bin" prefilter in.exr -o 'chain_%m.exr' --to hcross --size 1024 --mips --levels 7 --stats 2>&1 |
	sed 's/^envmap: stats: /  /'

ours=$(best3 "$bin" prefilter in.hdr -o 'c256_%m.exr' --to hcross --size 256 --mips --levels 9)
if [ -x "$cmft" ]; then
	theirs=$(best3 "$cmft" --input in.hdr --filter radiance --srcFaceSize 256 \
		--dstFaceSize 256 --excludeBase false --mipCount 9 --glossScale 10 \
		--glossBias 1 --lightingModel blinnbrdf --edgeFixup none \
		--numCpuProcessingThreads "$(nproc)" --useOpenCL false --outputNum 1 \
		--output0 cmft_out --output0params dds,rgba16f,cubemap)
	awk -v a="$ours" -v b="$theirs" 'BEGIN {
		printf "256-face 9-level chain: envmap %.3f s, cmft %.3f s: %.1fx (goal >= 20x)\n",
			a, b, b / a }'
else
	echo "256-face 9-level chain: envmap $ours s (cmft not built: no $peers)"
fi

"$bin" convert in.exr -o c256.exr --to hcross --size 256 --float --compression none --quiet
echo "accuracy against the brute force (the 256-face chain's levels, cmgen roughness):"
"$acc" c256.exr hcross 256 9 | sed 's/^/  /'
