#!/bin/sh
# bench/bake_cycles.sh ENVMAP [BENCH_QUALITY [BENCH_EMBREE]]: issue 9's
# goals against Blender Cycles 3.4 (Debian `blender`, CPU; installed by
# tools/bench_deps.sh, for bench only), side by side in one run:
#   1. quality per second, 1 / (time x MSE against the converged Cycles
#      reference), on scenes/lit-room.obj, 512x256 latlong, box-filtered
#      texels: envmap at its defaults and 64 spp (whole process) against
#      Cycles at 64 spp, 16 bounces (its render op, which leaves out
#      Blender's start-up; the whole blender process is printed too);
#      overall, near the emitter, elsewhere. Goal 2x. Best of 2 runs each.
#   2. mean radiance of envmap's bake against the reference: within 1%;
#      and the orientation check (the reference mirrored would not match)
#   3. bench_embree's 1M-triangle sphere, closed around the probe, lit by
#      a 2 x 2 m emitter inside, 8 spp: paths/s (texels x spp / time) of
#      envmap (defaults) against Cycles (16 bounces, --importer new), path
#      tracing alone (envmap's --stats trace, Cycles' log from its first
#      sample to Finished) and whole processes; and envmap's 1 -> 2 thread
#      scaling of path shading (trace time, best of 3 each). Goal 1.9x.
# The reference (Cycles 4096 spp, ~15 minutes on 2 cores) and the sphere
# are made once under build/bench/. Without blender: a skip message.
set -eu
top=$(cd "$(dirname "$0")/.." && pwd)
bin=$(cd "$(dirname "${1:-./envmap}")" && pwd)/$(basename "${1:-./envmap}")
BENCH_QUALITY=${2:-$top/build/bench/bench_quality}
embree=${3:-$top/build/bench/bench_embree}
case $embree in /*) ;; *) embree=$(pwd)/$embree ;; esac
if ! sh "$top/tools/bench_deps.sh" >/dev/null 2>&1; then
	echo "bake_cycles: skipped: no blender (install it as root: sh tools/bench_deps.sh)"
	exit 0
fi
. "$top/bench/lit_room.sh"
if [ ! -r "$cycles_py" ]; then
	echo "bake_cycles: skipped: no $cycles_py (the workspace's shared/tools; or set CYCLES_RENDER)"
	exit 0
fi
lit_ref
# other work on the machine skews every timing below, the thread scaling most
echo "bake_cycles: $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg)"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f", a / b }'; }

ours=1e9 op=1e9 wall=1e9
for i in 1 2; do
	bake "$dir/envmap.exr"
	ours=$(best "$ours" "$bake_wall")
	# not the reference's seed 0: its first 64 samples would be these
	cycles "$dir/cycles.exr" 64 --seed 1
	op=$(best "$op" "$cycles_op")
	wall=$(best "$wall" "$cycles_wall")
done
quality "envmap, defaults, 64 spp" "$ours" "$dir/envmap.exr"
set -- "$qps_all" "$qps_ceiling" "$qps_other"
quality "Cycles 64 spp, 16 bounces (render op)" "$op" "$dir/cycles.exr"
r_all=$(ratio "$1" "$qps_all")
echo "1. quality/s, envmap / Cycles: all ${r_all}x, near the emitter $(ratio "$2" "$qps_ceiling")x," \
	"elsewhere $(ratio "$3" "$qps_other")x (goal 2x); with Cycles' whole process ($wall s," \
	"not its render op $op s): all $(awk -v a="$1" -v b="$qps_all" -v w="$wall" -v o="$op" 'BEGIN { printf "%.2f", a / b * w / o }')x"
sed -n 's/^mean ref \(.*\) test \(.*\) ratio \(.*\)/2. mean radiance: envmap \2, reference \1: ratio \3 (goal within 1%)/p' "$dir/envmap.exr.q"
sed -n 's/^orientation: /   orientation, envmap against the reference: /p' "$dir/envmap.exr.q"
sed -n 's/^orientation: mse \([^ ]*\) as is, \([^ ]*\) mirrored.*/   orientation, Cycles 64 against the reference: mse \1 as is, \2 mirrored/p' "$dir/cycles.exr.q"

# 3. The sphere: bench_embree's OBJ (its grey Kd 0.5), plus an emitter.
sph=$top/build/bench/sphere-lit
if [ ! -f "$sph/sphere.obj" ]; then
	[ -x "$embree" ] || make -s -C "$top" "${embree#"$top"/}" >/dev/null
	mkdir -p "$sph"
	"$embree" "$sph/sphere.tmp" >/dev/null
	printf 'usemtl light\nv -1 5 -1\nv 1 5 -1\nv 1 5 1\nv -1 5 1\nf -4 -3 -2 -1\n' >> "$sph/sphere.tmp"
	printf 'newmtl grey\nKd 0.5 0.5 0.5\nnewmtl light\nKd 0 0 0\nKe 20 20 20\n' > "$sph/bench.mtl"
	mv "$sph/sphere.tmp" "$sph/sphere.obj"
fi
scene=$sph/sphere.obj probe=0,0,0 spp=8
paths=$((512 * 256 * spp))
trace() { sed -n 's/.* trace \([0-9.]*\) s.*/\1/p' "$dir/stats"; }
ours=1e9 wall=1e9 t1=1e9 t2=1e9 samp=1e9
# the scaling's two timings alone vary by 10-20% from run to run on this
# shared machine (the CPU time does not: 6.06 s on one thread, 6.15 s on
# two): a third pair of runs for them, best of three each
for i in 1 2 3; do
	bake "$dir/sphere.exr" --spp $spp --stats 2> "$dir/stats"
	t2=$(best "$t2" "$(trace)")
	[ "$i" = 3 ] || {
		ours=$(best "$ours" "$bake_wall")
		cycles "$dir/sphere-cycles.exr" $spp --importer new
		samp=$(best "$samp" "$cycles_sampling")
		wall=$(best "$wall" "$cycles_wall")
	}
	bake "$dir/sphere.exr" --spp $spp --stats --threads 1 2> "$dir/stats"
	t1=$(best "$t1" "$(trace)")
done
awk -v p=$paths -v s=$spp -v e="$ours" -v t="$t2" -v c="$samp" -v w="$wall" 'BEGIN {
	printf "3. paths/s, 1M-triangle lit sphere, 512x256, %d spp: path tracing alone envmap %.3f M (trace %.2f s), Cycles %.3f M (sampling %.2f s): %.2fx; whole processes %.2f s and %.2f s: %.2fx\n",
		s, p / t / 1e6, t, p / c / 1e6, c, c / t, e, w, w / e }'
awk -v a="$t1" -v b="$t2" 'BEGIN {
	printf "   path shading, 1 -> 2 threads: trace %.2f s -> %.2f s: %.2fx (goal 1.9x)\n", a, b, a / b }'
