#!/bin/sh
# bench/bake_quality.sh ENVMAP [BAKE ARGS...]: issue 9's quality per second
# of one envmap bake of scenes/lit-room.obj: 512x256 latlong from the probe
# -0.5,1.4,0.6, 64 spp and envmap's defaults unless BAKE ARGS say otherwise
# (e.g. --spp 256, --max-bounces 16, --threads 1). Wall time of the whole
# bake; MSE against the converged Cycles reference (bench/lit_room.sh
# renders it when missing; LIT_REF=FILE uses another) overall, near the
# emitter and elsewhere (regions: bench/bench_quality.c); 1 / (time x MSE).
#   sh bench/bake_quality.sh ./envmap --spp 256
set -eu
top=$(cd "$(dirname "$0")/.." && pwd)
bin=$(cd "$(dirname "${1:-./envmap}")" && pwd)/$(basename "${1:-./envmap}")
[ $# -gt 0 ] && shift
. "$top/bench/lit_room.sh"
lit_ref
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
bake "$dir/envmap.exr" "$@"
quality "envmap${*:+ $*}" "$bake_wall" "$dir/envmap.exr"
sed -n 's/^mean ref \(.*\) test \(.*\) ratio \(.*\)/mean radiance \2, reference \1: ratio \3/p' "$dir/envmap.exr.q"
