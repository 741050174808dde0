#!/bin/sh
# tests/valgrind.sh: envmap under valgrind's memcheck on a representative
# set of command lines (make valgrind): lookup, convert, info, diff, bake
# and error paths. A run fails when valgrind reports an invalid read or
# write, a use of uninitialised memory, an invalid free, or a definite or
# indirect leak (valgrind exits VG_RC), or when envmap's own exit status is
# not the expected one. "Possibly lost" and "still reachable" blocks are
# not errors: libgomp's and OpenEXR's thread pools keep theirs until exit.
#
#   sh tests/valgrind.sh [-v] PATH/TO/envmap      (a plain, unsanitized build)
set -u
verbose=false
if [ "${1-}" = -v ]; then
	verbose=true
	shift
fi
if [ $# -ne 1 ]; then
	echo "usage: sh tests/valgrind.sh [-v] PATH/TO/envmap" >&2
	exit 2
fi
case $1 in
/*) BIN=$1 ;;
*) BIN=$(pwd)/$1 ;;
esac
[ -x "$BIN" ] || { echo "valgrind.sh: '$BIN': not an executable" >&2; exit 2; }
command -v valgrind >/dev/null || { echo "valgrind.sh: valgrind is not installed" >&2; exit 2; }

D=tests/data
for f in $D/city_128x64_dwab.exr $D/yc_half.exr $D/tiled_mip_float.exr \
	$D/png_rgb16.png $D/png_palette2_trns.png $D/png_rgb8_adam7.png \
	scenes/lecture-room.obj scenes/textured-room.obj; do
	[ -r "$f" ] || { echo "valgrind.sh: '$f': test data missing" >&2; exit 2; }
done
T=$(mktemp -d "${TMPDIR:-/tmp}/envmap-valgrind.XXXXXX") || exit 2
trap 'rm -rf "$T"' EXIT
trap 'exit 130' HUP INT TERM

# Valgrind's own status, distinct from every envmap status (0 1 2 130 143).
VG_RC=99
VG="valgrind -q --leak-check=full --show-leak-kinds=definite,indirect \
--errors-for-leak-kinds=definite,indirect --error-exitcode=$VG_RC \
--track-origins=yes --num-callers=30"
# Idle OpenMP threads sleep instead of spinning: valgrind runs one thread
# at a time, and a spinning one only burns the others' time slices.
OMP_WAIT_POLICY=passive
export OMP_WAIT_POLICY

pass=0
fail=0
IN=/dev/null # stdin of the next case

# vg NAME EXPECT ARGS...: envmap ARGS under valgrind, stdin $IN; EXPECT is
# an exit status, or "fail" for any status but 0 and VG_RC.
vg() {
	v_name=$1 v_want=$2
	shift 2
	v_t0=$(date +%s)
	$VG --log-file="$T/vg.log" "$BIN" "$@" <"$IN" >"$T/out" 2>"$T/err"
	v_rc=$?
	IN=/dev/null
	v_why=""
	if [ "$v_rc" = "$VG_RC" ]; then
		v_why="valgrind reported errors"
	elif [ "$v_want" = fail ]; then
		[ "$v_rc" != 0 ] || v_why="exit 0, expected a failure"
	elif [ "$v_rc" != "$v_want" ]; then
		v_why="exit $v_rc, expected $v_want"
	fi
	if [ -z "$v_why" ]; then
		pass=$((pass + 1))
		if $verbose; then
			echo "ok   $v_name ($(($(date +%s) - v_t0)) s, exit $v_rc)"
		fi
	else
		fail=$((fail + 1))
		echo "FAIL $v_name: $v_why: envmap $*"
		sed 's/^/  stderr: /' "$T/err" | head -5
		sed 's/^/  /' "$T/vg.log" | head -60
	fi
}

C=$D/city_128x64_dwab.exr

# ---- lookup ----
vg lookup-args 0 lookup --layout hcross --size 4 -- -0.24,0,0.97
vg lookup-reflect 0 lookup --reflect -l sphere -s 9 0,0,-1 0.6,0,0.8
printf '1 0 0\n# comment\n\n0,1,0\n0 0 1\n' >"$T/vectors"
IN=$T/vectors vg lookup-stdin 0 lookup -l exr-cube -s 64
vg lookup-map 0 lookup "$C" 0,1,0 -0.24,0,0.97
vg lookup-map-nearest 0 lookup --filter nearest "$C" 0.4,0.74,0.54
vg lookup-bad-vectors 1 lookup -l sphere -s 9 0,0,0 -0.24,0,0.97 1,2 nan,0,1

# ---- convert (builds the inputs of what follows) ----
vg convert-exr-png 0 convert "$C" -o "$T/ball.png" --to sphere --size 32 --exposure -2 --depth 16
vg convert-latlong-hcross-exr 0 convert "$C" -o "$T/cross.exr" --to hcross --size 16 --float
vg convert-png-hdr 0 convert "$T/ball.png" -o "$T/ball_latlong.hdr" --to latlong --size 16
vg convert-faces 0 convert "$C" -o "$T/sky_%s.exr" --to faces --compression piz
vg convert-batch 0 convert "$C" $D/yc_half.exr -o "$T/%n_probe.hdr" --to angular --size 16
vg convert-rotate-bilinear 0 convert "$T/cross.exr" -o "$T/oct.png" --to octahedral --size 16 \
	--filter bilinear --rotate 90,10,5 --flip x --threads 2
vg convert-stdout 0 convert $D/yc_half.exr -o - --format exr --to exr-cube --size 4 \
	--compression dwab
vg convert-compressions 0 convert "$C" $D/multipart_half.exr -o "$T/%n_b44.exr" --to vstrip \
	--size 4 --compression b44 --stats
vg convert-png8 0 convert "$T/cross.exr" -o "$T/strip.png" --to hstrip --size 4 --depth 8 \
	--png-level 9 --quiet
IN=$T/ball.png vg info-stdin 0 info -
IN=$T/ball_latlong.hdr vg convert-stdin 0 convert - -o "$T/stdin.png" --to vcross --size 8 --filter nearest

# ---- help ----
vg help 0 --help
vg help-bake 0 help bake
vg version 0 --version

# ---- info ----
vg info 0 info "$C" "$T/ball.png" "$T/ball_latlong.hdr" "$T/sky_%s.exr"
vg info-json 0 info --json "$T/cross.exr" $D/yc_half.exr $D/png_rgb16.png \
	$D/png_palette2_trns.png
vg info-json-square 0 info --json --from sphere $D/png_rgb8_adam7.png

# ---- diff ----
vg diff-same 0 diff "$C" "$T/sky_%s.exr"
vg diff-different 1 diff --json "$C" "$T/ball.png"
vg diff-tolerance 0 diff --quiet --tolerance 0.5 "$T/cross.exr" "$T/ball_latlong.hdr"

# ---- bake ----
vg bake-albedo 0 bake scenes/lecture-room.obj -o "$T/room.exr" --to hcross --size 16 --shade albedo
vg bake-path 0 bake scenes/lecture-room.obj -o "$T/room.png" --to sphere --size 16 --spp 4 \
	--bounces 2 --threads 2
vg bake-textured 0 bake scenes/textured-room.obj -o "$T/tex.hdr" --to latlong --size 8 --shade albedo
vg bake-background-map 0 bake scenes/lecture-room.obj -o "$T/bg.exr" --to latlong --size 8 \
	--spp 1 --shade path --background "$C" --origin 1,0.5,-1 --quiet
vg bake-normal 0 bake scenes/lecture-room.obj -o "$T/n.exr" --to octahedral --size 8 --shade normal
vg bake-distance 0 bake scenes/lecture-room.obj -o "$T/d.exr" --to exr-latlong --size 4 \
	--shade distance --float

# ---- error paths: a failing status, and still valgrind-clean ----
head -c 600 "$C" >"$T/truncated.exr"
head -c 2000 "$T/ball.png" >"$T/truncated.png"
printf '#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 4 +X 8\n\002\002\000\010garbage' >"$T/bad.hdr"
printf 'not an image at all\n' >"$T/junk.exr"
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99\n' >"$T/bad.obj"
printf 'mtllib missing.mtl\nusemtl nothing\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nfoo bar\n' >"$T/warn.obj"
vg err-missing-file 1 info "$T/missing.exr"
vg err-missing-faces fail convert "$T/none_%s.exr" -o "$T/x.exr" --to latlong
vg err-truncated-exr 1 info "$T/truncated.exr"
vg err-truncated-png fail convert "$T/truncated.png" -o "$T/x.exr" --to latlong
vg err-bad-hdr 1 lookup "$T/bad.hdr" 0,0,1
vg err-junk 2 diff "$T/junk.exr" "$C"
vg err-no-layout-tiled 1 info $D/tiled_mip_float.exr
vg err-crasher-exr 1 info tests/crashers/exr/oom-huge-tiles.exr
vg err-usage-convert 2 convert "$C" --to hcross
vg err-usage-option 2 lookup --layout nosuch --size 4 0,0,1
vg err-usage-size 2 bake scenes/lecture-room.obj -o "$T/x.exr" --to hcross --size 0
vg err-bad-obj 1 bake "$T/bad.obj" -o "$T/x.exr" --to hcross --size 4
vg err-missing-obj 1 bake "$T/missing.obj" -o "$T/x.exr" --to hcross --size 4
vg warn-obj 0 bake "$T/warn.obj" -o "$T/w.exr" --to hcross --size 4 --shade albedo
vg err-unwritable 1 convert "$C" -o "$T/no/such/dir/x.exr" --to hcross --size 4

echo "valgrind.sh: $pass passed, $fail failed"
[ "$fail" = 0 ]
