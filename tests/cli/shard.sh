#!/bin/sh
# tests/cli/shard.sh: bake --shard K/N and envmap merge (issue 9): the
# README's GNU parallel recipe run on this machine (Debian `parallel`),
# 2 and 3 shards merged against one run (every texel within 1e-5
# relative), shards the same bytes with any --threads, and the refusals:
# shards of another scene, size, layout or seed, overlapping or missing
# ranges, files that are not shards (exit 1, one message naming the
# file, no output, an existing output untouched), and the usage errors
# of --shard (exit 2).
#
#   sh tests/cli/shard.sh [-v] PATH/TO/envmap
#
# Prints "FAIL name: what differed" for each failing case and, last, the
# line "N passed, M failed"; exits 1 if any failed. About two seconds.

set -u

HERE=$(cd "$(dirname "$0")" && pwd) || exit 2
# shellcheck source=tests/cli/lib.sh
. "$HERE/lib.sh"
start shard "$@"
ROOM=$HERE/../../scenes/lecture-room.obj
need "$ROOM"
command -v parallel >/dev/null 2>&1 || {
	echo "shard.sh: GNU parallel missing (sh tools/deps.sh installs it)" >&2
	exit 2
}
# a small path bake, exact files; 25 samples, so that the shards differ
# in size (3: 8, 8 and 9; 2: 12 and 13) and a plain average of their
# means would be wrong
B="--to latlong --size 16 --spp 25 --float --compression none"

# same_texels A B: every texel of A and B (nearest lookups along 400
# directions of a Fibonacci sphere) within 1e-5 relative; sets $worst.
# lookup prints 6 significant digits: a last digit apart is under 1e-5
# of the larger value, which the test takes as its denominator.
same_texels() {
	sphere_dirs 400 >"$T/dirs"
	"$BIN" lookup "$1" --filter nearest <"$T/dirs" >"$T/la" 2>"$T/lerr" &&
		"$BIN" lookup "$2" --filter nearest <"$T/dirs" >"$T/lb" 2>>"$T/lerr" || {
		worst=
		setup="$setup; lookup failed: $(show "$T/lerr")"
		return 1
	}
	worst=$(paste "$T/la" "$T/lb" | awk -F '\t' '{ for (c = 6; c <= 8; c++) {
		a = $c; b = $(c + 9); d = a - b; if (d < 0) d = -d
		m = a < 0 ? -a : a; if (b > m) m = b; if (-b > m) m = -b
		r = m > 0 ? d / m : d; if (r > w) w = r } } END { printf "%.3g", w + 0 }')
	true_that "$worst <= 1e-5"
}

# ==== 1. the README's recipe: GNU parallel, then merge ====
setup=
must bake "$ROOM" $B -o "$T/one.exr"
# (the README runs it with --sshlogin; here on this machine)
parallel --will-cite "'$BIN'" bake "'$ROOM'" $B --shard {}/3 -o "'$T/s3-{}.exr'" -q \
	::: 1 2 3 </dev/null >"$T/par-out" 2>"$T/par-err" ||
	setup="$setup; parallel failed: $(show "$T/par-err")"
must merge "$T/s3-3.exr" "$T/s3-1.exr" "$T/s3-2.exr" -o "$T/m3.exr" --float
same_texels "$T/one.exr" "$T/m3.exr"
ok=$?
note "3 shards merged against one run: worst relative difference $worst"
why=$setup
[ "$ok" = 0 ] || why="$why; worst relative difference ${worst:-?}, want <= 1e-5"
result parallel-3-shards-merged-is-one-run "$why"
# ... and diff agrees: the same map
setup=
run diff "$T/one.exr" "$T/m3.exr" --json
why=$setup
[ "$rc" = 0 ] || why="$why; diff exit $rc: $(show "$T/out")"
[ "$(jq -r .same "$T/out" 2>/dev/null)" = true ] || why="$why; diff says not the same"
result parallel-3-shards-diff-same "$why"

# two shards, one of them on one thread: the same
setup=
must bake "$ROOM" $B --shard 1/2 -j 1 -o "$T/s2-1.exr" &&
	must bake "$ROOM" $B --shard 2/2 -j 2 -o "$T/s2-2.exr" &&
	must merge "$T/s2-1.exr" "$T/s2-2.exr" -o "$T/m2.exr" --float
same_texels "$T/one.exr" "$T/m2.exr"
ok=$?
note "2 shards merged against one run: worst relative difference $worst"
why=$setup
[ "$ok" = 0 ] || why="$why; worst relative difference ${worst:-?}, want <= 1e-5"
result two-shards-merged-is-one-run "$why"

# a shard is the same bytes with any --threads
setup=
must bake "$ROOM" $B --shard 1/2 -j 2 -o "$T/s2-1j2.exr"
why=$setup
cmp -s "$T/s2-1.exr" "$T/s2-1j2.exr" || why="$why; --shard 1/2 with -j 1 and -j 2 differ"
result shard-threads-same-bytes "$why"

# merge --json, read by jq; the shards are float whatever the options
run merge "$T/s2-1.exr" "$T/s2-2.exr" -o "$T/mj.exr" --json
why=
[ "$rc" = 0 ] || why="$why; exit $rc: $(show "$T/err")"
[ "$(jq -r '"\(.shards) \(.spp) \(.layout) \(.size)"' "$T/out" 2>/dev/null)" = "2 25 latlong 16" ] ||
	why="$why; json $(show "$T/out")"
result merge-json "$why"
setup=
must bake "$ROOM" --to latlong --size 16 --spp 25 --shard 1/2 -o "$T/half.exr"
run info --json "$T/half.exr"
why=$setup
[ "$(jq -r .pixel_type "$T/out" 2>/dev/null)" = float ] || why="$why; a shard without --float: $(show "$T/out")"
result shard-always-float "$why"

# ==== 2. what merge refuses: exit 1, one message, no output ====
KEEP=$T/keep.exr
cp "$T/one.exr" "$KEEP"
# refuse NAME FILE ERE SHARDS...: merging SHARDS into a new file and
# over a copy of keep.exr exits 1 with one line "envmap: 'FILE': ..."
# matching ERE, writes nothing and leaves the copy as it was.
refuse() {
	f_name=$1 f_file=$2 f_ere=$3
	shift 3
	why=$setup
	for target in "$T/new.exr" "$T/old.exr"; do
		rm -f "$T/new.exr"
		cp "$KEEP" "$T/old.exr"
		run merge "$@" -o "$target"
		[ "$rc" = 1 ] || why="$why; exit $rc, want 1"
		one_err "$f_file" "$f_ere" ': ' || why="$why; stderr $(show "$T/err")"
		[ -e "$T/new.exr" ] && why="$why; an output was written"
		cmp -s "$KEEP" "$T/old.exr" || why="$why; the existing output changed"
		ls "$T" | grep -q '^\.' && why="$why; a temporary file was left"
	done
	result "$f_name" "$why"
}
box() { # FILE: a closed box around the origin (another scene)
	printf 'v %s\n' '-1 -1 -1' '1 -1 -1' '1 1 -1' '-1 1 -1' '-1 -1 1' '1 -1 1' '1 1 1' \
		'-1 1 1' >"$1"
	printf 'f %s\n' '1 2 3' '1 3 4' '5 8 7' '5 7 6' '1 5 6' '1 6 2' '4 3 7' '4 7 8' \
		'1 4 8' '1 8 5' '2 6 7' '2 7 3' >>"$1"
}
box "$T/box.obj"
setup=
must bake "$T/box.obj" --origin 0,0,0 --background 1,1,1 $B --shard 2/2 -o "$T/other-scene.exr"
refuse merge-other-scene "$T/other-scene.exr" "scene [0-9a-f]+, but '.*' has scene" \
	"$T/s2-1.exr" "$T/other-scene.exr"
setup=
must bake "$ROOM" --to latlong --size 8 --spp 25 --shard 2/2 -o "$T/other-size.exr"
refuse merge-other-size "$T/other-size.exr" "size 8, but '.*s2-1.exr' has size 16" \
	"$T/s2-1.exr" "$T/other-size.exr"
setup=
must bake "$ROOM" --to hcross --size 16 --spp 25 --shard 2/2 -o "$T/other-layout.exr"
refuse merge-other-layout "$T/other-layout.exr" "layout hcross, but .* has layout latlong" \
	"$T/s2-1.exr" "$T/other-layout.exr"
setup=
must bake "$ROOM" $B --seed 5 --shard 2/2 -o "$T/other-seed.exr"
refuse merge-other-seed "$T/other-seed.exr" "seed 5, but .* has seed 1" \
	"$T/s2-1.exr" "$T/other-seed.exr"
setup=
must bake "$ROOM" $B --origin 0.5,0,0 --shard 2/2 -o "$T/other-origin.exr"
refuse merge-other-origin "$T/other-origin.exr" "origin 0.5,0,0, but" \
	"$T/s2-1.exr" "$T/other-origin.exr"
setup=
refuse merge-overlap "$T/s3-2.exr" "samples 8\\+8 overlap those of '.*s2-1.exr' \\(0\\+12\\)" \
	"$T/s2-1.exr" "$T/s3-2.exr" "$T/s3-3.exr"
refuse merge-same-shard-twice "$T/s2-1.exr" "overlap" "$T/s2-1.exr" "$T/s2-1.exr" "$T/s2-2.exr"
refuse merge-missing-middle "$T/s3-3.exr" "samples 8..15, before its own, are in no shard" \
	"$T/s3-1.exr" "$T/s3-3.exr"
refuse merge-missing-end "$T/s3-2.exr" "samples 16..24, after its own, are in no shard" \
	"$T/s3-1.exr" "$T/s3-2.exr"
setup=
must convert "$T/one.exr" --to latlong --size 16 -o "$T/converted.exr"
refuse merge-not-a-bake "$T/converted.exr" "no bake record" "$T/converted.exr"
setup=
must bake "$ROOM" --to latlong --size 16 --spp 25 --noise 0.5 -o "$T/noisy.exr"
refuse merge-adaptive "$T/noisy.exr" "baked with --noise" "$T/noisy.exr"
refuse merge-missing-file "$T/nope.exr" "no such file" "$T/s2-1.exr" "$T/nope.exr"

# ==== 3. usage errors: exit 2, no output ====
usage() { # NAME ERE ARGS...
	u_name=$1 u_ere=$2
	shift 2
	rm -f "$T/u.exr"
	run "$@"
	why=
	[ "$rc" = 2 ] || why="$why; exit $rc, want 2"
	E=$u_ere awk 'NR == 1 { ok = $0 ~ ("^envmap: .*" ENVIRON["E"]) } END { exit !(ok && NR == 2) }' \
		"$T/err" || why="$why; stderr $(show "$T/err")"
	[ -e "$T/u.exr" ] && why="$why; an output was written"
	result "$u_name" "$why"
}
usage usage-shard-3-of-2 "'3/2'" bake "$ROOM" $B --shard 3/2 -o "$T/u.exr"
usage usage-shard-0-of-4 "'0/4'" bake "$ROOM" $B --shard 0/4 -o "$T/u.exr"
usage usage-shard-no-slash "'2'" bake "$ROOM" $B --shard 2 -o "$T/u.exr"
usage usage-shard-more-than-spp "more shards than samples" bake "$ROOM" $B --shard 1/26 -o "$T/u.exr"
usage usage-shard-noise "--noise" bake "$ROOM" $B --shard 1/2 --noise 0.1 -o "$T/u.exr"
usage usage-shard-time "--time" bake "$ROOM" $B --shard 1/2 --time 5 -o "$T/u.exr"
usage usage-shard-png "one OpenEXR file" bake "$ROOM" --to latlong --shard 1/2 -o "$T/u.png"
usage usage-merge-no-output "-o OUT is required" merge "$T/s2-1.exr"
usage usage-merge-no-shards "no shards" merge -o "$T/u.exr"

echo "$pass passed, $fail failed"
[ "$fail" = 0 ]
