# bench/lit_room.sh: sourced by bench/bake_quality.sh and bench/bake_cycles.sh
# (issue 9): the lit room, its converged Cycles reference, timed renders
# with either renderer and quality per second.  Expects $top (the
# repository) and $bin (envmap, absolute); sets the rest.
#
# The reference: Blender Cycles 3.4 (Debian `blender`, CPU), REF_SPP (4096)
# samples, 16 bounces, 512x256, box filter, columns mirrored into envmap's
# latlong; made once into build/bench/ (a 2-core machine: ~15 minutes),
# or taken from $LIT_REF.
scene=$top/scenes/lit-room.obj
probe=-0.5,1.4,0.6
REF_SPP=${REF_SPP:-4096}
ref=${LIT_REF:-$top/build/bench/lit-room-cycles-$REF_SPP.exr}
qtool=${BENCH_QUALITY:-$top/build/bench/bench_quality}
case $qtool in /*) ;; *) qtool=$(pwd)/$qtool ;; esac
. "$top/bench/timing.sh"
cycles_py=${CYCLES_RENDER:-$(shared_dir)/tools/cycles_render.py}
[ -x "$qtool" ] || make -s -C "$top" "${qtool#"$top"/}" >/dev/null

elapsed() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.3f", b - a }'; }

# cycles OUT SPP [cycles_render.py args...]: render $scene from $probe
# (the lit room unless changed) with Cycles, 512x256, 16 bounces, box filter,
# columns flipped into envmap's orientation. Sets cycles_wall (the whole
# blender process), cycles_op (its TIMING line's render op: Cycles'
# sync, BVH, render and the EXR write, without Blender's start-up) and
# cycles_sampling (the path tracing alone).
cycles() {
	out=$1 spp=$2
	shift 2
	t0=$(now)
	nice -n "${CYCLES_NICE:-0}" blender -b --factory-startup -P "$cycles_py" -- \
		--obj "$scene" --cam "$probe" --samples "$spp" --bounces 16 --res 512x256 \
		--filter box "$@" --out "$out.raw.exr" > "$out.log" 2>&1 || {
		echo "cycles_render.py failed; its log:" >&2
		tail -5 "$out.log" >&2
		return 1
	}
	cycles_wall=$(elapsed "$t0")
	cycles_op=$(sed -n 's/^TIMING:.* render op \([0-9.]*\) s.*/\1/p' "$out.log")
	# the log's clock from its first sample to "Finished": path tracing alone
	cycles_sampling=$(awk -F'|' '/\| Sample 0\// && !a { a = $2 } /\| Finished/ { b = $2 }
		function sec(t, n, f) { sub(/.*Time:/, "", t); n = split(t, f, ":"); return n == 3 ? f[1] * 3600 + f[2] * 60 + f[3] : f[1] * 60 + f[2] }
		END { printf "%.3f", sec(b) - sec(a) }' "$out.log")
	"$qtool" flip "$out.raw.exr" "$out"
	rm -f "$out.raw.exr"
}

# The converged reference, rendered when missing (niced: it is long).
lit_ref() {
	[ -f "$ref" ] && return 0
	command -v blender >/dev/null 2>&1 || { echo "no reference $ref and no blender" >&2; return 1; }
	mkdir -p "$(dirname "$ref")"
	echo "rendering the reference: Cycles $REF_SPP spp, 16 bounces (minutes; once)" >&2
	CYCLES_NICE=10 cycles "$ref.tmp.exr" "$REF_SPP" &&
		mv "$ref.tmp.exr" "$ref" &&
		echo "reference: $ref, Cycles render op $cycles_op s, whole process $cycles_wall s" >&2
}

# bake OUT [bake args...]: envmap on $scene, 512x256 latlong from $probe, 64 spp unless the args say otherwise; sets bake_wall (the whole
# process).
bake() {
	out=$1
	shift
	t0=$(now)
	"$bin" bake "$scene" -o "$out" --to latlong --size 256 --origin "$probe" --spp 64 \
		--float --quiet "$@"
	bake_wall=$(elapsed "$t0")
}

# quality NAME SECONDS IMAGE: MSE against the reference per region and
# quality per second 1 / (SECONDS x MSE); sets qps_all qps_ceiling
# qps_other and prints one line; bench_quality's whole report (means,
# orientation) is left in IMAGE.q.
quality() {
	"$qtool" compare "$ref" "$3" > "$3.q" || return 1
	set -- "$1" "$2" $(sed -n 's/^mse all \(.*\) ceiling \(.*\) other \(.*\) emitter \(.*\)/\1 \2 \3 \4/p' "$3.q")
	qps_all=$(awk -v t="$2" -v m="$3" 'BEGIN { print 1 / (t * m) }')
	qps_ceiling=$(awk -v t="$2" -v m="$4" 'BEGIN { print 1 / (t * m) }')
	qps_other=$(awk -v t="$2" -v m="$5" 'BEGIN { print 1 / (t * m) }')
	printf '%s: %.2f s; MSE all %.4g, near emitter %.4g, elsewhere %.4g (emitter texels, left out: %.3g); quality/s %.4g, %.4g, %.4g\n' \
		"$1" "$2" "$3" "$4" "$5" "$6" "$qps_all" "$qps_ceiling" "$qps_other"
}
