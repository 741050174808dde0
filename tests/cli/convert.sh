#!/bin/sh
# shellcheck disable=SC2086,SC2046 # $F, $NEAR and number lists are split on purpose
# shellcheck disable=SC2012 # ls -A lists a directory of plain names
# tests/cli/convert.sh: end-to-end tests of envmap convert, info, diff and
# lookup MAP on two real HDRIs (tests/data/city.exr, courtyard.exr).
#
#   sh tests/cli/convert.sh [-v] PATH/TO/envmap
#
# Prints "FAIL name: what differed" for each failing case and, last, the
# line "N passed, M failed"; exits 1 if any failed. Works from any
# directory (a relative binary path is taken relative to the current one);
# the test data is found relative to this script. -v prints the measured
# figures (PSNRs and the like) on stderr as "note:" lines; skipped cases
# are reported on stderr as "skip:" lines either way.
#
# Image quality is measured with `envmap diff --json`: the tone-mapped
# (x / (1 + x)) PSNR of two maps sampled in direction space. The bounds
# below sit about 2 dB under the lower of the values measured with two
# versions of the area filter (commit 62e7a6a, "bilinear alone below 2x
# footprint", and the one before it; each case says what was measured),
# so a real loss of quality fails while a retuned filter does not.

set -u

HERE=$(cd "$(dirname "$0")" && pwd) || exit 2
# shellcheck source=tests/cli/lib.sh
. "$HERE/lib.sh"
start convert "$@"
DATA=$HERE/../data
need "$DATA/city.exr" "$DATA/courtyard.exr" "$DATA/matcap_basic_1.exr" "$DATA/png_rgb8.png"
F='--float --compression none' # exact intermediates: only resampling errs
NEAR='--filter nearest'

# ---- helpers ----

# one_line ERE: stderr is exactly one line, matching ERE.
one_line() {
	E=$1 awk '{ ok = $0 ~ ENVIRON["E"] } END { exit !(ok && NR == 1) }' "$T/err"
}

# usage_err ERE: stderr is "envmap: <ERE>" and "try 'envmap convert --help'".
usage_err() {
	E=$1 awk 'NR == 1 { ok = $0 ~ ("^envmap: .*" ENVIRON["E"]) }
		NR == 2 { ok2 = $0 == "try '\''envmap convert --help'\''" }
		END { exit !(ok && ok2 && NR == 2) }' "$T/err"
}

# at_least NAME VALUE BOUND WHAT: VALUE >= BOUND (dB), else a failure.
at_least() {
	why=$setup
	if [ -z "$2" ]; then
		why="$why; no $4 measured"
	elif ! true_that "$2 >= $3"; then
		why="$why; $4 $2 dB, want >= $3"
	fi
	result "$1" "$why"
}

# The output directory of the error cases: one existing output, keep.exr.
KEEP=$T/keep.exr
fresh_od() {
	rm -rf "$T/od"
	mkdir "$T/od" && cp "$KEEP" "$T/od/keep.exr"
}
# od_intact: keep.exr unchanged and nothing else (no temporary file) in
# the output directory; else $od_why says what.
od_intact() {
	od_why=
	cmp -s "$KEEP" "$T/od/keep.exr" || od_why="; existing output keep.exr changed"
	l=$(ls -A "$T/od" | tr '\n' ' ')
	[ "$l" = 'keep.exr ' ] || od_why="$od_why; output directory holds: $l"
	[ -z "$od_why" ]
}

# ---- test inputs: the HDRIs as 256x128 latlongs (float, exact) ----
setup=
CITY=$DATA/city.exr
COURT=$DATA/courtyard.exr
must convert "$CITY" --to latlong --size 128 $F -o "$T/city.exr"
must convert "$COURT" --to latlong --size 128 $F -o "$T/court.exr"
must convert "$T/city.exr" --to latlong --size 32 -o "$KEEP"
if [ -n "$setup" ]; then
	echo "convert.sh: cannot make the test inputs: ${setup#; }" >&2
	exit 2
fi

# ==== 1. round trips: latlong -> LAYOUT -> latlong on real HDRIs ====
#
# Each 256x128 latlong goes to a layout at the matching size (face 64 =
# width / 4, side 128 = 2 faces: what convert picks by default) and back
# to 256x128 with the default area filter. Its PSNR against the input is
# compared with that of the input turned by half a texel of longitude
# (--rotate 180/256 = 0.703125 degrees): an off-by-half-a-texel layout
# would do no better than that copy.
#
# Measured on the full-band HDRIs (tone-mapped PSNR, dB) with the area
# filter as it is now (trilinear, a sub-sample per 2x2 source texels):
#                    city   courtyard
#   half-texel turn  34.45  30.80
#   cube layouts     36.66  30.53  (hcross vcross hstrip vstrip faces:
#                                   the very same samples)
#   exr-cube         36.69  30.56
#   exr-latlong      39.59  33.80
#   octahedral       33.14  27.77
#   angular          30.43  25.50
#   sphere           31.19  25.77
#   angular 256      36.22  30.56  (twice the side)
#   sphere 512       35.26  29.51  (four times the side)
# The bounds (the RT_TABLE) sit about 1.5 dB under these. (A sharper
# filter, bilinear alone below a 2x footprint, scored about 1 dB higher
# here, but aliased: the checkerboard test of test_sample.c went from
# 0.003 to 0.026 RMS with a -0.5 LOD bias; envmap stays alias-free.) On
# this full-band content few layouts beat the half-texel turn by 3 dB at
# the matching size: two area-filtered resamplings blur by about a texel
# each, as much as the turn does; the cube at face W/4 has only 3/4 of
# the latlong's texels, and sphere and angular at side 2F have half its
# rows (the sphere squeezes everything behind it into the rim).
#
# So the margin over the half-texel turn is asserted on band-limited
# copies of the same maps (256x128 -> 32x16 -> 256x128, smooth at the
# scale of a texel), where resampling error is small and a half-texel
# offset is not. Margins measured there (city, courtyard; the turn itself
# 44.62 and 41.11 dB):
#   cube layouts +9.6 +6.3   exr-cube +9.3 +6.2   exr-latlong +15.2 +11.3
#   octahedral   +5.5 +2.8   angular  +0.8 -1.4   sphere      +1.4  -4.1
#   angular 256 +10.0 +6.6   sphere 512 +7.9 +1.3
# Asserted margins (the last column): 3 dB where that holds with room;
# octahedral 1 dB; angular at side 128 is only about as good as the turn
# (-2.5 dB); sphere at side 128 cannot beat it on the courtyard (its rim),
# so only "within 6 dB"; at twice the side angular beats it by 3 dB, and
# sphere at four times the side is at least as good as the turn (0 dB:
# the final area-filtered downsampling from side 512 blurs).

#      layout       size  city  court  margin
RT_TABLE='hcross       64  35    29     3
vcross       64  35    29     3
hstrip       64  35    29     3
vstrip       64  35    29     3
faces        64  35    29     3
exr-cube     64  35    29     3
exr-latlong  128 37.5  32     3
octahedral   128 31.5  26     1
angular      128 29    24     -2.5
sphere       128 29.5  24     -6
angular      256 34.5  29     3
sphere       512 33.5  28     0'

# round_trip IN LAYOUT SIZE BACK: IN -> LAYOUT at SIZE -> 256x128 BACK;
# the tone-mapped PSNR of BACK against IN in $psnr.
round_trip() {
	case $2 in
	faces) mid=$T/mid_%s.exr ;;
	*) mid=$T/mid.exr ;;
	esac
	psnr=
	must convert "$1" --to "$2" --size "$3" $F -o "$mid" &&
		must convert "$mid" --to latlong --size 128 $F -o "$4" &&
		psnr "$1" "$4"
}

D=0.703125 # half a texel of a 256-wide latlong, in degrees
for m in city court; do
	setup=
	must convert "$T/$m.exr" --to latlong --rotate $D $F -o "$T/$m-turn.exr" &&
		psnr "$T/$m.exr" "$T/$m-turn.exr"
	turn=$psnr
	note "$m: half-texel turn $turn dB"
	# the half-texel turn itself is clearly not the identity
	why=$setup
	true_that "${turn:-99} < 40" || why="$why; half-texel turn PSNR ${turn:-?} dB, want < 40"
	result "turn-$m-is-a-change" "$why"
	# band-limited copy and its own half-texel turn
	setup=
	must convert "$T/$m.exr" --to latlong --size 16 $F -o "$T/$m-lo.exr" &&
		must convert "$T/$m-lo.exr" --to latlong --size 128 $F -o "$T/$m-bl.exr" &&
		must convert "$T/$m-bl.exr" --to latlong --rotate $D $F -o "$T/$m-bl-turn.exr" &&
		psnr "$T/$m-bl.exr" "$T/$m-bl-turn.exr"
	bl_turn=$psnr
	bl_setup=$setup
	note "$m band-limited: half-texel turn $bl_turn dB"
	while read -r L S BC BCT M <&3; do
		case $m in city) B=$BC ;; *) B=$BCT ;; esac
		setup=
		round_trip "$T/$m.exr" "$L" "$S" "$T/$m-back-$L-$S.exr"
		note "$m: latlong -> $L $S -> latlong $psnr dB (margin over the turn $(awk "BEGIN { printf \"%+.2f\", ${psnr:-0} - ${turn:-0} }"))"
		at_least "roundtrip-$m-$L-$S" "$psnr" "$B" "round trip PSNR"
		# band-limited: beats the half-texel turn by MARGIN dB
		case $L in vcross | hstrip | vstrip | faces) continue ;; esac # = hcross
		setup=$bl_setup
		round_trip "$T/$m-bl.exr" "$L" "$S" "$T/$m-bl-back.exr"
		note "$m band-limited: $L $S $psnr dB (margin $(awk "BEGIN { printf \"%+.2f\", ${psnr:-0} - ${bl_turn:-0} }"))"
		at_least "roundtrip-vs-turn-$m-$L-$S" "$psnr" "$(awk "BEGIN { print ${bl_turn:-999} + $M }")" \
			"band-limited round trip PSNR (half-texel turn ${bl_turn:-?} dB + margin $M)"
	done 3<<EOF
$RT_TABLE
EOF
	# Every cube layout is read in place by the same sampler: the five
	# round trips give the very same latlong, byte for byte.
	why=
	for L in vcross hstrip vstrip faces; do
		cmp -s "$T/$m-back-hcross-64.exr" "$T/$m-back-$L-64.exr" ||
			why="$why; back from $L differs from back from hcross"
	done
	result "roundtrip-$m-cube-layouts-agree" "$why"
done

# ==== 2. the cube layouts are permutations of one another ====
# Same face size, --filter nearest: A -> B -> A gives A back exactly.
setup=
must convert "$T/city.exr" --to hcross --size 32 $NEAR $F -o "$T/p-hcross.exr"
for L in vcross hstrip vstrip faces; do
	case $L in faces) b=$T/p-faces_%s.exr ;; *) b=$T/p-$L.exr ;; esac
	setup=
	must convert "$T/p-hcross.exr" --to $L $NEAR $F -o "$b" &&
		must convert "$b" --to hcross $NEAR $F -o "$T/p-back-$L.exr"
	why=$setup
	run diff "$T/p-hcross.exr" "$T/p-back-$L.exr" --json
	v=$(jget max_abs "$T/out")
	[ "$rc" = 0 ] || why="$why; diff exit $rc"
	[ "$v" = 0 ] || why="$why; max_abs $v, want 0"
	result "permute-hcross-$L-hcross-diff" "$why"
	why=$setup
	cmp -s "$T/p-hcross.exr" "$T/p-back-$L.exr" || why="$why; files differ"
	result "permute-hcross-$L-hcross-cmp" "$why"
done
# Between two non-hcross layouts, straight: the same file as via hcross.
setup=
must convert "$T/p-vcross.exr" --to hstrip $NEAR $F -o "$T/p-vh.exr"
why=$setup
cmp -s "$T/p-vh.exr" "$T/p-hstrip.exr" || why="$why; vcross -> hstrip differs from hcross -> hstrip"
result permute-vcross-hstrip "$why"
setup=
must convert "$T/p-faces_%s.exr" --to vstrip $NEAR $F -o "$T/p-fv.exr"
why=$setup
cmp -s "$T/p-fv.exr" "$T/p-vstrip.exr" || why="$why; faces -> vstrip differs from hcross -> vstrip"
result permute-faces-vstrip "$why"
setup=
must convert "$T/p-vstrip.exr" --to vcross $NEAR $F -o "$T/p-vv.exr"
why=$setup
cmp -s "$T/p-vv.exr" "$T/p-vcross.exr" || why="$why; vstrip -> vcross differs from hcross -> vcross"
result permute-vstrip-vcross "$why"
# With the default area filter at the same face size: exact up to float
# rounding (measured: max_abs 1.9e-6 on values up to 3500, 176 dB).
setup=
must convert "$T/p-vcross.exr" --to hcross $F -o "$T/p-area.exr" && psnr "$T/p-hcross.exr" "$T/p-area.exr"
at_least permute-area-filter "$psnr" 120 "vcross -> hcross (area) PSNR"

# ==== 3. exr-latlong and exr-cube agree with OpenEXR's exrenvmap ====
# exrenvmap filters (radius 1, 5x5 samples), so the agreement is not
# exact. Measured (62e7a6a, then the filter before it): latlong -> cube
# 42.67 (45.02) dB, courtyard 38.62 (39.75) dB; cube -> latlong 51.04
# (51.57) dB; ours mirrored (--flip x) 15.5 dB; exrenvmap's cube against
# our hcross (the GL table) in direction space 37.27 (38.42) dB.
if command -v exrenvmap >/dev/null 2>&1; then
	X=$T/x
	mkdir "$X"
	setup=
	must convert "$CITY" --to exr-latlong --size 128 -o "$X/a.exr"
	why=$setup
	if command -v exrheader >/dev/null 2>&1; then
		exrheader "$X/a.exr" 2>&1 | grep -q 'envmap (type envmap): latitude-longitude' ||
			why="$why; exrheader does not see an envmap latlong attribute"
	fi
	run info --json "$X/a.exr"
	[ "$(jget layout "$T/out")" = exr-latlong ] || why="$why; layout $(jget layout "$T/out")"
	result exrenvmap-attribute "$why"

	exrenvmap -c -w 64 "$X/a.exr" "$X/ref-cube.exr" >"$T/err" 2>&1 ||
		setup="$setup; exrenvmap -c failed: $(show "$T/err")"
	must convert "$X/a.exr" --to exr-cube --size 64 -o "$X/ours-cube.exr" &&
		psnr "$X/ref-cube.exr" "$X/ours-cube.exr"
	ours=$psnr
	note "exrenvmap latlong -> cube: $ours dB"
	at_least exrenvmap-latlong-to-cube "$ours" 40.5 "agreement with exrenvmap -c"
	setup=
	must convert "$X/ours-cube.exr" --to exr-cube --flip x -o "$X/flip-cube.exr" &&
		psnr "$X/ref-cube.exr" "$X/flip-cube.exr"
	note "exrenvmap latlong -> cube, ours mirrored: $psnr dB"
	at_least exrenvmap-cube-mirrored-is-worse "$(awk "BEGIN { print ${ours:-0} - ${psnr:-999} }")" 20 \
		"agreement lost by mirroring"
	# exrenvmap's cube against our own GL-table cube, in direction space
	setup=
	must convert "$X/a.exr" --to hcross --size 64 -o "$X/ours-hcross.exr" &&
		psnr "$X/ref-cube.exr" "$X/ours-hcross.exr"
	note "exrenvmap cube vs our hcross: $psnr dB"
	at_least exrenvmap-cube-vs-hcross "$psnr" 35 "exrenvmap cube against our hcross"

	setup=
	must convert "$CITY" --to exr-cube --size 64 -o "$X/c.exr"
	exrenvmap -l -w 256 "$X/c.exr" "$X/ref-ll.exr" >"$T/err" 2>&1 ||
		setup="$setup; exrenvmap -l failed: $(show "$T/err")"
	must convert "$X/c.exr" --to exr-latlong --size 128 -o "$X/ours-ll.exr" &&
		psnr "$X/ref-ll.exr" "$X/ours-ll.exr"
	ours=$psnr
	note "exrenvmap cube -> latlong: $ours dB"
	at_least exrenvmap-cube-to-latlong "$ours" 48.5 "agreement with exrenvmap -l"
	setup=
	must convert "$X/ours-ll.exr" --to exr-latlong --flip x -o "$X/flip-ll.exr" &&
		psnr "$X/ref-ll.exr" "$X/flip-ll.exr"
	note "exrenvmap cube -> latlong, ours mirrored: $psnr dB"
	at_least exrenvmap-latlong-mirrored-is-worse "$(awk "BEGIN { print ${ours:-0} - ${psnr:-999} }")" 20 \
		"agreement lost by mirroring"

	setup=
	must convert "$COURT" --to exr-latlong --size 128 -o "$X/ca.exr"
	exrenvmap -c -w 64 "$X/ca.exr" "$X/cref.exr" >"$T/err" 2>&1 ||
		setup="$setup; exrenvmap -c failed: $(show "$T/err")"
	must convert "$X/ca.exr" --to exr-cube --size 64 -o "$X/cours.exr" &&
		psnr "$X/cref.exr" "$X/cours.exr"
	note "exrenvmap latlong -> cube (courtyard): $psnr dB"
	at_least exrenvmap-courtyard "$psnr" 36.5 "agreement with exrenvmap -c"
else
	skip "exrenvmap not installed (Debian package openexr): 7 cases"
fi

# ==== 4. I/O errors: exit 1, one message naming the file, no output ====
B=$T/bad
mkdir "$B"
head -c 1000 "$CITY" >"$B/trunc.exr"
setup=
must convert "$T/city.exr" --to latlong --size 64 --depth 16 -o "$B/good.png"
must convert "$T/city.exr" --to latlong --size 64 -o "$B/good.hdr"
if [ -n "$setup" ]; then
	result bad-inputs-setup "$setup"
fi
n=$(wc -c <"$B/good.png")
head -c $((n / 2)) "$B/good.png" >"$B/trunc.png"
n=$(wc -c <"$B/good.hdr")
head -c $((n / 2)) "$B/good.hdr" >"$B/trunc.hdr"
n=$(wc -c <"$CITY")
head -c $((n - 100)) "$CITY" >"$B/short.exr" # header whole, pixels short
printf 'v/1\001' >"$B/corrupt.exr"            # magic, then garbage
head -c 3000 /dev/urandom >>"$B/corrupt.exr"
printf 'v/1\001\002\000\000\000' >"$B/corrupt2.exr" # magic, version 2
head -c 3000 /dev/urandom >>"$B/corrupt2.exr"
: >"$B/empty.exr"
for x in exr png hdr; do
	# random bytes that do not happen to start like an image
	{ printf 'xx'; head -c 3000 /dev/urandom; } >"$B/random.$x"
done

# bad_in NAME MSG_ERE INPUT [CONVERT ARGS]: convert INPUT fails cleanly.
bad_in() {
	b_name=$1 b_msg=$2 b_in=$3
	shift 3
	why=
	fresh_od
	run convert "$b_in" --to hcross "$@" -o "$T/od/new.exr"
	[ "$rc" = 1 ] || why="$why; exit $rc, want 1"
	one_err "$b_in" "$b_msg" || why="$why; stderr $(show "$T/err"), want one line 'envmap: '$b_in': ...$b_msg'"
	[ -s "$T/out" ] && why="$why; stdout $(show "$T/out")"
	run convert "$b_in" --to hcross "$@" -o "$T/od/keep.exr"
	[ "$rc" = 1 ] || why="$why; over an existing output: exit $rc, want 1"
	od_intact || why="$why$od_why"
	result "$b_name" "$why"
}
bad_in bad-truncated-exr . "$B/trunc.exr"
bad_in bad-short-exr . "$B/short.exr"
bad_in bad-truncated-png . "$B/trunc.png"
bad_in bad-truncated-hdr . "$B/trunc.hdr"
bad_in bad-corrupt-exr . "$B/corrupt.exr"
bad_in bad-corrupt-exr-v2 . "$B/corrupt2.exr"
bad_in bad-empty-file . "$B/empty.exr"
bad_in bad-random-exr . "$B/random.exr"
bad_in bad-random-png . "$B/random.png"
bad_in bad-random-hdr . "$B/random.hdr"
bad_in bad-missing-file . "$B/nosuch.exr"
bad_in bad-directory . "$B"
# png_rgb8.png is 3x2: no layout has that shape.
bad_in bad-no-layout-shape 'matches no layout' "$DATA/png_rgb8.png"
# A square image could be sphere, angular or octahedral.
bad_in bad-square-needs-from '--from' "$DATA/matcap_basic_1.exr"
# --from a layout the image does not fit: both the size and the layout.
bad_in bad-from-does-not-fit '1024x512.*hcross' "$CITY" --from hcross

# Usage errors: exit 2, the message and the "try" line, nothing written.
fresh_od
run convert "$T/city.exr" --to latlong -o "$T/od/out.tif"
why=
[ "$rc" = 2 ] || why="$why; exit $rc, want 2"
usage_err "out\\.tif" || why="$why; stderr $(show "$T/err")"
od_intact || why="$why$od_why"
result bad-output-extension "$why"

run convert "$T/city.exr" --to latlong -o -
why=
[ "$rc" = 2 ] || why="$why; exit $rc, want 2"
usage_err "--format" || why="$why; stderr $(show "$T/err")"
[ -s "$T/out" ] && why="$why; something on stdout"
result bad-stdout-needs-format "$why"

# Output errors.
run convert "$T/city.exr" --to latlong -o /nonexistent/dir/out.exr
why=
[ "$rc" = 1 ] || why="$why; exit $rc, want 1"
one_err /nonexistent/dir/out.exr . || why="$why; stderr $(show "$T/err")"
[ -e /nonexistent ] && why="$why; /nonexistent exists"
result bad-output-no-directory "$why"

for o in "$T/od" "$T/od/"; do
	for fmt in "--format exr" ""; do
		fresh_od
		run convert "$T/city.exr" --to latlong $fmt -o "$o"
		why=
		[ "$rc" = 1 ] || why="$why; exit $rc, want 1"
		one_err "$o" ': is a directory$' || why="$why; stderr $(show "$T/err")"
		od_intact || why="$why$od_why"
		n=bad-output-is-directory
		case $o in */) n=bad-output-names-directory ;; esac
		result "$n${fmt:+-with-format}" "$why"
	done
done
run convert "$T/city.exr" --to latlong -o "$T/nosuch/"
why=
[ "$rc" = 1 ] || why="$why; exit $rc, want 1"
one_err "$T/nosuch/" 'names a directory' || why="$why; stderr $(show "$T/err")"
result bad-output-trailing-slash "$why"

# The output's directory is checked once, before any input is read: the
# truncated input is never reached, and the message comes once.
run convert "$T/city.exr" "$B/trunc.exr" "$T/court.exr" --to latlong -o /nonexistent/dir/%n.exr
why=
[ "$rc" = 1 ] || why="$why; exit $rc, want 1"
one_err /nonexistent/dir/city.exr 'no such file or directory$' || why="$why; stderr $(show "$T/err")"
result bad-output-directory-before-reading "$why"

# --format against a known extension: a usage error, nothing written.
fresh_od
run convert "$T/city.exr" --to latlong --format png -o "$T/od/weird.exr"
why=
[ "$rc" = 2 ] || why="$why; exit $rc, want 2"
usage_err "weird\\.exr'?: --format png, but the name says exr" || why="$why; stderr $(show "$T/err")"
od_intact || why="$why$od_why"
result bad-format-against-extension "$why"
# ... while a name without a known extension takes it
run convert "$T/city.exr" --to latlong --size 8 --format png -o "$T/od/plain.img"
why=
[ "$rc" = 0 ] || why="$why; exit $rc: $(show "$T/err")"
[ "$(head -c 4 "$T/od/plain.img" | od -An -tx1 | tr -d ' ')" = 89504e47 ] || why="$why; not a PNG"
result format-for-unknown-extension "$why"

if [ "$(id -u)" = 0 ]; then
	skip "bad-output-readonly-directory: running as root (chmod 555 does not stop root)"
else
	fresh_od
	chmod 555 "$T/od"
	run convert "$T/city.exr" --to latlong -o "$T/od/new.exr"
	why=
	[ "$rc" = 1 ] || why="$why; exit $rc, want 1"
	one_err "$T/od/new.exr" . || why="$why; stderr $(show "$T/err")"
	od_intact || why="$why$od_why"
	chmod 755 "$T/od"
	result bad-output-readonly-directory "$why"
fi

# A write that fails half way (the file size limit; SIGXFSZ ignored, so
# write() fails with EFBIG): exit 1, the old output intact and the
# temporary file removed. The limit is 8 blocks of 512 bytes (or 1 KiB).
# (An existing keep.$x for PNG and HDR: a --format against the name is
# refused before any work.)
for x in exr png hdr; do
	fresh_od
	[ $x = exr ] || cp "$KEEP" "$T/od/keep.$x"
	(
		trap '' XFSZ
		ulimit -f 8 && exec "$BIN" convert "$T/city.exr" --to latlong --compression none \
			-o "$T/od/keep.$x"
	) </dev/null >"$T/out" 2>"$T/err"
	rc=$?
	why=
	[ "$rc" = 1 ] || why="$why; exit $rc, want 1"
	one_err "$T/od/keep.$x" . || why="$why; stderr $(show "$T/err")"
	cmp -s "$KEEP" "$T/od/keep.$x" || why="$why; existing output keep.$x changed"
	[ $x = exr ] || rm -f "$T/od/keep.$x"
	od_intact || why="$why$od_why"
	result "bad-write-too-large-$x" "$why"
done

# stdout that cannot be written: exit 1 and ONE message.
for x in exr png hdr; do
	"$BIN" convert "$T/city.exr" --to latlong --size 32 -o - --format $x \
		</dev/null >/dev/full 2>"$T/err"
	rc=$?
	why=
	[ "$rc" = 1 ] || why="$why; exit $rc, want 1"
	one_line "^envmap: '" || why="$why; stderr $(show "$T/err"), want one line"
	result "bad-stdout-full-$x" "$why"
done

# A file name as long as the file system allows is a good output name
# (the temporary file next to it must not need a longer one).
nm=$(getconf NAME_MAX "$T" 2>/dev/null)
case $nm in
'' | *[!0-9]*) skip "long-output-name: getconf NAME_MAX failed" ;;
*)
	[ "$nm" -gt 1000 ] && nm=255
	long=$(awk -v n="$nm" 'BEGIN { s = ""; while (length(s) < n - 4) s = s "a"; print s ".exr" }')
	fresh_od
	run convert "$T/city.exr" --to latlong --size 16 -o "$T/od/$long"
	why=
	[ "$rc" = 0 ] || why="$why; exit $rc, want 0"
	[ -s "$T/err" ] && why="$why; stderr $(show "$T/err")"
	[ -s "$T/od/$long" ] || why="$why; no output"
	rm -f "$T/od/$long"
	od_intact || why="$why$od_why"
	result long-output-name "$why"
	;;
esac

# ==== 5. options ====
# dims FILE WxH: info --json of FILE says that size.
dims() {
	why=$setup
	run info --json "$1"
	[ "$rc" = 0 ] || why="$why; info exit $rc: $(show "$T/err")"
	d="$(jget width "$T/out")x$(jget height "$T/out")"
	[ "$d" = "$2" ] || why="$why; $d, want $2"
}
size_case() { # NAME IN LAYOUT SIZE|'' WxH
	setup=
	o=$T/s-$1.exr
	if [ -n "$4" ]; then
		must convert "$2" --to "$3" --size "$4" -o "$o"
	else
		must convert "$2" --to "$3" -o "$o"
	fi
	dims "$o" "$5"
	result "$1" "$why"
}
size_case size-hcross-32 "$T/city.exr" hcross 32 128x96
size_case size-latlong-32 "$T/city.exr" latlong 32 64x32
size_case size-sphere-50 "$T/city.exr" sphere 50 50x50
size_case size-vstrip-16 "$T/city.exr" vstrip 16 16x96
size_case size-exr-cube-16 "$T/city.exr" exr-cube 16 16x96
# Default: keep the resolution (latlong width W <-> face W/4 <-> side W/2).
size_case default-latlong-to-hcross "$T/city.exr" hcross '' 256x192
size_case default-hcross-to-latlong "$T/s-default-latlong-to-hcross.exr" latlong '' 256x128
size_case default-hcross-to-sphere "$T/s-default-latlong-to-hcross.exr" sphere '' 128x128
size_case default-hcross-to-vcross "$T/s-default-latlong-to-hcross.exr" vcross '' 192x256
size_case default-latlong-to-octahedral "$T/city.exr" octahedral '' 128x128
size_case default-sphere-to-hstrip "$T/s-default-hcross-to-sphere.exr" hstrip '' 384x64

# --format png -o -: a PNG on stdout, which info reads back from stdin
# (tone-mapped: city.exr clips 27% of its texels at 1, with a warning).
"$BIN" convert "$T/city.exr" --to octahedral --size 32 --format png --tonemap reinhard -o - </dev/null \
	>"$T/stdout.png" 2>"$T/err"
rc=$?
why=
[ "$rc" = 0 ] || why="$why; exit $rc"
[ -s "$T/err" ] && why="$why; stderr $(show "$T/err")"
[ "$(head -c 4 "$T/stdout.png" | od -An -tx1 | tr -d ' \n')" = 89504e47 ] ||
	why="$why; stdout does not start with \\x89PNG"
"$BIN" info --json - <"$T/stdout.png" >"$T/out" 2>"$T/err" || why="$why; info - failed: $(show "$T/err")"
[ "$(jget layout "$T/out") $(jget width "$T/out")" = "octahedral 32" ] ||
	why="$why; read back: $(show "$T/out")"
result stdout-png "$why"

# info_is NAME FILE KEY WANT
info_is() {
	why=$setup
	run info --json "$2"
	v=$(jget "$3" "$T/out")
	[ "$rc" = 0 ] || why="$why; info exit $rc: $(show "$T/err")"
	[ "$v" = "$4" ] || why="$why; $3 '$v', want '$4'"
	result "$1" "$why"
}
setup=
must convert "$T/city.exr" --to latlong --size 16 -o "$T/d8.png"
info_is png-depth-default "$T/d8.png" pixel_type 8-bit
setup=
must convert "$T/city.exr" --to latlong --size 16 --depth 16 -o "$T/d16.png"
info_is png-depth-16 "$T/d16.png" pixel_type 16-bit
setup=
must convert "$T/city.exr" --to latlong --size 16 -o "$T/half.exr"
info_is exr-half-default "$T/half.exr" pixel_type half
setup=
must convert "$T/city.exr" --to latlong --size 16 --float -o "$T/float.exr"
info_is exr-float "$T/float.exr" pixel_type float
info_is exr-compression-default "$T/half.exr" compression zip
for c in none rle zips zip piz pxr24 b44 b44a dwaa dwab; do
	setup=
	must convert "$T/city.exr" --to hcross --size 16 --compression $c -o "$T/c-$c.exr"
	info_is "exr-compression-$c" "$T/c-$c.exr" compression $c
done

# mean_radiance and brightest direction of a file, from info --json
radiance() {
	run info --json "$1"
	mean=$(jarr mean_radiance "$T/out")
	dir=$(jarr direction "$T/out")
}
radiance "$T/city.exr"
mean0=$mean dir0=$dir
note "city 256x128: mean radiance $mean0, brightest direction $dir0"
# --exposure EV scales radiance by 2^EV.
for ev in 1 -1; do
	setup=
	must convert "$T/city.exr" --to latlong --float --exposure $ev -o "$T/ev.exr"
	radiance "$T/ev.exr"
	why=$setup
	echo "$mean0 $mean $ev" | awk '{ k = 2 ^ $7; ok = NF == 7
		for (i = 1; i <= 3; i++) { r = $(i + 3) / ($i * k); if (!(r > 0.99 && r < 1.01)) ok = 0 }
		exit !ok }' || why="$why; mean radiance ($mean), was ($mean0)"
	result "exposure$ev" "$why"
done
# dir_is NAME FILE 'X Y Z': the brightest direction is that, within 0.01.
dir_is() {
	radiance "$2"
	why=$setup
	echo "$dir $3" | awk '{ ok = NF == 6
		for (i = 1; i <= 3; i++) { e = $i - $(i + 3); if (!(e > -0.01 && e < 0.01)) ok = 0 }
		exit !ok }' || why="$why; brightest direction ($dir), want ($3)"
	result "$1" "$why"
}
set -- $dir0 0 0 0
x0=$1 y0=$2 z0=$3
# Yaw 90 degrees about +Y (right-handed): (x, y, z) -> (z, y, -x).
setup=
must convert "$T/city.exr" --to latlong --float --rotate 90 -o "$T/rot.exr"
dir_is rotate-90-moves-sun "$T/rot.exr" "$z0 $y0 $(awk "BEGIN { print -($x0) }")"
setup=
must convert "$T/city.exr" --to hcross --float --rotate 90 -o "$T/roth.exr"
dir_is rotate-90-hcross "$T/roth.exr" "$z0 $y0 $(awk "BEGIN { print -($x0) }")"
setup=
must convert "$T/city.exr" --to latlong --float --flip x -o "$T/flipx.exr"
dir_is flip-x-mirrors-sun "$T/flipx.exr" "$(awk "BEGIN { print -($x0) }") $y0 $z0"
setup=
must convert "$T/city.exr" --to latlong --float --flip y -o "$T/flipy.exr"
dir_is flip-y-mirrors-sun "$T/flipy.exr" "$x0 $(awk "BEGIN { print -($y0) }") $z0"

# Several inputs: %n is each input's base name.
mkdir "$T/n"
run convert "$T/city.exr" "$T/court.exr" --to hcross --size 16 -o "$T/n/%n-cube.exr"
why=
[ "$rc" = 0 ] || why="$why; exit $rc: $(show "$T/err")"
l=$(ls -A "$T/n" | tr '\n' ' ')
[ "$l" = 'city-cube.exr court-cube.exr ' ] || why="$why; wrote: $l"
result several-inputs-percent-n "$why"
run convert "$T/city.exr" "$T/court.exr" --to hcross --size 16 -o "$T/n/one.exr"
why=
[ "$rc" = 2 ] || why="$why; exit $rc, want 2"
usage_err '%n' || why="$why; stderr $(show "$T/err")"
[ -e "$T/n/one.exr" ] && why="$why; wrote one.exr"
result several-inputs-need-percent-n "$why"

# Two inputs with one output (the same base name): a usage error naming
# both and the output, before any work.
mkdir "$T/n2" "$T/col"
cp "$T/city.exr" "$T/n2/city.exr"
for second in "$T/n2/city.exr" "$T/./city.exr"; do
	run convert "$T/city.exr" "$second" --to hcross --size 16 -o "$T/col/%n.exr"
	why=
	[ "$rc" = 2 ] || why="$why; exit $rc, want 2"
	usage_err "'$T/city.exr' and '$second' both map to '$T/col/city.exr'" ||
		why="$why; stderr $(show "$T/err")"
	[ -z "$(ls -A "$T/col")" ] || why="$why; wrote: $(ls -A "$T/col" | tr '\n' ' ')"
	case $second in */./*) result several-inputs-same-file-one-output "$why" ;;
	*) result several-inputs-one-output "$why" ;; esac
done
# ... and an output that is another input, which would be read replaced
cp "$T/city.exr" "$T/col/a.exr"
cp "$T/city.exr" "$T/col/a_x.exr"
run convert "$T/col/a.exr" "$T/col/a_x.exr" --to hcross --size 16 -o "$T/col/%n_x.exr"
why=
[ "$rc" = 2 ] || why="$why; exit $rc, want 2"
usage_err "'$T/col/a_x.exr': the output of '$T/col/a.exr' would replace the input '$T/col/a_x.exr'" ||
	why="$why; stderr $(show "$T/err")"
cmp -s "$T/city.exr" "$T/col/a_x.exr" || why="$why; a_x.exr changed"
result several-inputs-output-is-another-input "$why"

# Progress: a line per input with --progress (stderr is a file here), a
# count at the end; none without it, none with -q.
rm -rf "$T/col"
mkdir "$T/col"
run convert "$T/city.exr" "$T/court.exr" --to hcross --size 16 -o "$T/col/%n.exr" --progress
why=
[ "$rc" = 0 ] || why="$why; exit $rc"
printf "envmap: [1/2] '%s' -> '%s'\nenvmap: [2/2] '%s' -> '%s'\nenvmap: 2 inputs: 2 converted, 0 up to date, 0 failed\n" \
	"$T/city.exr" "$T/col/city.exr" "$T/court.exr" "$T/col/court.exr" >"$T/want"
cmp -s "$T/want" "$T/err" || why="$why; stderr $(show "$T/err"), want $(show "$T/want")"
result progress-lines "$why"
for q in "" "-q --progress"; do
	run convert "$T/city.exr" "$T/court.exr" --to hcross --size 16 -o "$T/col/%n.exr" $q
	why=
	[ "$rc" = 0 ] || why="$why; exit $rc"
	[ -s "$T/err" ] && why="$why; stderr $(show "$T/err")"
	result "progress-off${q:+-quiet}" "$why"
done
# on a terminal (script(1) gives one), without asking
if command -v script >/dev/null 2>&1 &&
	script -qec true /dev/null </dev/null >/dev/null 2>&1; then
	BIN="$BIN" T="$T" script -qec '"$BIN" convert "$T/city.exr" "$T/court.exr" --to hcross --size 16 -o "$T/col/%n.exr"' \
		/dev/null </dev/null >"$T/tty" 2>&1
	why=
	grep -q "^envmap: \[2/2\] '$T/court.exr' -> '$T/col/court.exr'" "$T/tty" ||
		why="; terminal showed $(show "$T/tty")"
	result progress-on-a-terminal "$why"
else
	skip "progress-on-a-terminal: no script(1)"
fi

# --update with faces: skipped while all six are there and newer, redone
# when one is missing.
setup=
must convert "$T/city.exr" --to faces --size 8 -o "$T/col/sky_%s.exr"
why=$setup
touch -d '2000-01-01' "$T/col/mtime-ref"
touch -r "$T/col/mtime-ref" "$T/col/sky_nz.exr" 2>/dev/null # older than the input
run convert "$T/city.exr" --to faces --size 8 -o "$T/col/sky_%s.exr" -u --stats
grep -q "up to date" "$T/err" && why="$why; an old face was taken as up to date"
[ "$T/col/sky_nz.exr" -nt "$T/col/mtime-ref" ] || why="$why; the old face was not redone"
run convert "$T/city.exr" --to faces --size 8 -o "$T/col/sky_%s.exr" -u --stats
[ "$(cat "$T/err")" = "envmap: stats: '$T/city.exr' -> '$T/col/sky_%s.exr': up to date, skipped" ] ||
	why="$why; second run: stderr $(show "$T/err")"
rm "$T/col/sky_py.exr"
run convert "$T/city.exr" --to faces --size 8 -o "$T/col/sky_%s.exr" -u
[ "$rc" = 0 ] && [ -s "$T/col/sky_py.exr" ] || why="$why; a missing face was not redone: exit $rc"
result update-faces "$why"

# --threads 1 and --threads 2: the same bytes (DWAB, sphere: the lossy
# compressor and the disc's rim are the most order-sensitive).
setup=
for t in 1 2; do
	must convert "$T/city.exr" --to sphere --size 128 --compression dwab --threads $t -o "$T/t$t.exr"
	must convert "$T/city.exr" --to hcross --size 64 --threads $t -o "$T/th$t.exr"
done
why=$setup
cmp -s "$T/t1.exr" "$T/t2.exr" || why="$why; sphere files differ"
cmp -s "$T/th1.exr" "$T/th2.exr" || why="$why; hcross files differ"
result threads-same-bytes "$why"

run convert "$T/city.exr" --to hcross --size 16 --stats -o "$T/stats.exr"
why=
[ "$rc" = 0 ] || why="$why; exit $rc"
grep -q "^envmap: stats: .*read .*resample .*write .*total" "$T/err" ||
	why="$why; no stats line in $(show "$T/err")"
[ -s "$T/stats.exr" ] || why="$why; no output"
result stats-line "$why"

# The layout a file records is read back: a square map needs no --from.
for x in exr png hdr; do
	setup=
	must convert "$T/city.exr" --to octahedral --size 32 -o "$T/oct.$x"
	why=$setup
	run info --json "$T/oct.$x"
	[ "$(jget layout "$T/out") $(jget layout_from "$T/out")" = "octahedral recorded" ] ||
		why="$why; layout $(jget layout "$T/out") from $(jget layout_from "$T/out")"
	run convert "$T/oct.$x" --to latlong -o "$T/oct-back.exr"
	[ "$rc" = 0 ] || why="$why; converting it back: exit $rc: $(show "$T/err")"
	result "recorded-layout-$x" "$why"
done

# From stdin, and in place.
"$BIN" convert - --to hcross --size 16 -o "$T/stdin.exr" <"$T/city.exr" >"$T/out" 2>"$T/err"
rc=$?
setup=
must convert "$T/city.exr" --to hcross --size 16 -o "$T/file.exr"
why=$setup
[ "$rc" = 0 ] || why="$why; exit $rc: $(show "$T/err")"
cmp -s "$T/stdin.exr" "$T/file.exr" || why="$why; differs from converting the file"
result input-from-stdin "$why"
cp "$T/city.exr" "$T/inplace.exr"
run convert "$T/inplace.exr" --to hcross --size 16 -o "$T/inplace.exr"
why=
[ "$rc" = 0 ] || why="$why; exit $rc: $(show "$T/err")"
cmp -s "$T/inplace.exr" "$T/file.exr" || why="$why; differs from converting a copy"
# the float input becomes half: said once
one_line "^envmap: warning: '.*/inplace\\.exr': the output replaces this input \\(float pixels written as half: --float keeps them\\)$" ||
	why="$why; stderr $(show "$T/err")"
result convert-in-place "$why"
# the same file under another name; -q silences the warning
cp "$T/city.exr" "$T/inplace.exr"
ln -s inplace.exr "$T/alias.exr"
run convert "$T/inplace.exr" --to hcross --size 16 --float -o "$T/alias.exr"
why=
[ "$rc" = 0 ] || why="$why; exit $rc"
one_line "^envmap: warning: '.*/inplace\\.exr': the output replaces this input$" || why="$why; stderr $(show "$T/err")"
run convert "$T/inplace.exr" --to hcross --size 16 -q -o "$T/inplace.exr"
[ -s "$T/err" ] && why="$why; -q: stderr $(show "$T/err")"
result convert-in-place-other-name "$why"

# ==== 6. info ====
run info --json "$CITY"
why=
[ "$rc" = 0 ] || why="$why; exit $rc"
for kv in format=exr width=1024 height=512 layout=latlong layout_from=shape \
	compression=dwab channels=3 pixel_type=float nan=0 inf=0 size=512 face_size=256; do
	v=$(jget "${kv%%=*}" "$T/out")
	[ "$v" = "${kv#*=}" ] || why="$why; ${kv%%=*} '$v', want '${kv#*=}'"
done
result info-json-city "$why"
cp "$T/out" "$T/city-info.json"
# The brightest texel is the sun: well above the horizon, very bright.
set -- $(jarr direction "$T/city-info.json") 0 0 0
why=
true_that "$2 > 0.3" || why="$why; brightest direction ($1, $2, $3) is not above the horizon"
v=$(jarr value "$T/city-info.json")
true_that "${v%% *} > 1000" || why="$why; brightest value $v"
result info-sun-above-horizon "$why"
note "city.exr brightest: $(jarr value "$T/city-info.json") at ($(jarr direction "$T/city-info.json"))"

run info "$CITY"
why=
[ "$rc" = 0 ] || why="$why; exit $rc"
for ere in '^format: +exr, float, dwab, 3 channels$' '^size: +1024x512$' \
	'^layout: +latlong, size 512, face 256 \(shape\)$' '^nan, inf: +0, 0$' \
	'^brightest: .* direction [0-9.]+,0\.[0-9]+,'; do
	grep -Eq -e "$ere" "$T/out" || why="$why; no line matching '$ere'"
done
result info-text-city "$why"

run info --json "$DATA/matcap_basic_1.exr" --from sphere
why=
[ "$rc" = 0 ] || why="$why; exit $rc: $(show "$T/err")"
for kv in width=512 height=512 layout=sphere layout_from=--from pixel_type=half \
	compression=dwab channels=3 nan=0; do
	v=$(jget "${kv%%=*}" "$T/out")
	[ "$v" = "${kv#*=}" ] || why="$why; ${kv%%=*} '$v', want '${kv#*=}'"
done
result info-json-matcap "$why"
run info "$DATA/matcap_basic_1.exr" --from sphere
why=
[ "$rc" = 0 ] || why="$why; exit $rc"
grep -Eq '^layout: +sphere, size 512, face 256 \(--from\)$' "$T/out" || why="$why; $(show "$T/out")"
result info-text-matcap "$why"

run info "$T/nosuch.exr"
why=
[ "$rc" = 1 ] || why="$why; exit $rc, want 1"
one_err "$T/nosuch.exr" . || why="$why; stderr $(show "$T/err")"
result info-missing-file "$why"

# ==== 7. diff ====
run diff "$CITY" "$CITY"
why=
[ "$rc" = 0 ] || why="$why; exit $rc, want 0"
grep -Eq 'psnr inf' "$T/out" || why="$why; no 'psnr inf' in $(show "$T/out")"
result diff-identical-text "$why"
run diff "$CITY" "$CITY" --json
why=
[ "$rc" = 0 ] || why="$why; exit $rc, want 0"
[ "$(jget psnr_tonemapped "$T/out")" = null ] || why="$why; $(show "$T/out")" # infinite
[ "$(jget max_abs "$T/out") $(jget same "$T/out")" = "0 true" ] || why="$why; $(show "$T/out")"
result diff-identical-json "$why"
run diff "$CITY" "$COURT" --json
why=
[ "$rc" = 1 ] || why="$why; exit $rc, want 1"
for k in a b face samples rmse psnr max_abs rmse_tonemapped psnr_tonemapped \
	max_abs_tonemapped same; do
	jget $k "$T/out" >/dev/null || why="$why; no \"$k\""
done
[ "$(jget same "$T/out")" = false ] || why="$why; same is not false"
note "diff city courtyard: $(jget psnr_tonemapped "$T/out") dB"
result diff-different-json "$why"
run diff "$CITY" "$COURT" --tolerance 5dB
why=
[ "$rc" = 0 ] || why="$why; exit $rc, want 0 (they differ by about 9 dB)"
result diff-tolerance "$why"
run diff "$CITY" "$COURT" --quiet
why=
[ "$rc" = 1 ] || why="$why; exit $rc, want 1"
[ -s "$T/out" ] && why="$why; stdout $(show "$T/out")"
result diff-quiet "$why"
run diff "$CITY" "$T/nosuch.exr"
why=
[ "$rc" = 2 ] || why="$why; exit $rc, want 2"
one_err "$T/nosuch.exr" . || why="$why; stderr $(show "$T/err")"
result diff-missing-file "$why"
# Different layouts of one map are the same map in direction space
# (measured: full-size city against its hcross, 56.9 dB; 47.5 before).
setup=
must convert "$CITY" --to hcross -o "$T/city-hcross.exr"
run diff "$CITY" "$T/city-hcross.exr" --tolerance 40dB
why=$setup
[ "$rc" = 0 ] || why="$why; exit $rc, want 0: $(show "$T/out")"
result diff-across-layouts "$why"

# ==== 8. lookup MAP ====
run lookup "$CITY" 0,1,0
why=
[ "$rc" = 0 ] || why="$why; exit $rc"
[ -s "$T/err" ] && why="$why; stderr $(show "$T/err")"
# Straight up in a 1024x512 latlong: u = 0.5, v = 0, texel (512, 0).
awk -F '\t' 'NR == 1 { ok = NF == 9 && $1 == "-" && $2 == "0.500000" && $3 == "0.000000" &&
	$4 == 512 && $5 == 0 && $6 > 0 && $7 > 0 && $8 > 0 && $9 == 1 } END { exit !(ok && NR == 1) }' \
	"$T/out" || why="$why; stdout $(show "$T/out")"
result lookup-map-latlong "$why"
cp "$T/out" "$T/up-latlong"
setup=
must convert "$CITY" --to hcross $NEAR -o "$T/city-hcross-nearest.exr"
run lookup "$T/city-hcross-nearest.exr" 0,1,0
why=$setup
[ "$rc" = 0 ] || why="$why; exit $rc"
# +Y face centre of a face-256 hcross: cell (1, 0), texel (384, 128).
awk -F '\t' 'NR == 1 { ok = NF == 9 && $1 == "+y" && $4 == 384 && $5 == 128 && $9 == 1 }
	END { exit !ok }' "$T/out" || why="$why; stdout $(show "$T/out")"
# the colour straight up agrees with the latlong's within 3 %
paste "$T/up-latlong" "$T/out" | awk -F '\t' '{ ok = 1
	for (i = 6; i <= 8; i++) { r = $(i + 9) / $i; if (!(r > 0.97 && r < 1.03)) ok = 0 }
	exit !ok }' || why="$why; colour $(show "$T/out") vs latlong $(show "$T/up-latlong")"
result lookup-map-hcross-same-colour "$why"
run lookup "$CITY" --layout hcross 0,1,0
why=
[ "$rc" = 2 ] || why="$why; exit $rc, want 2"
[ -s "$T/out" ] && why="$why; stdout $(show "$T/out")"
result lookup-map-with-layout-is-usage "$why"

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
