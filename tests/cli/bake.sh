#!/bin/sh
# shellcheck disable=SC2086 # $F and number lists are split on purpose
# shellcheck disable=SC2012 # ls -A lists a directory of plain names
# tests/cli/bake.sh: end-to-end tests of envmap bake (issue 4): albedo in
# every layout of scenes/lecture-room.obj, cross against sphere, the
# furnace test, an analytic direct-light case, determinism across thread
# counts, the normal and distance AOVs, bad scenes and usage errors,
# backgrounds (a colour and an HDRI), and the budgets of issue 9
# (--noise, --time, --error-out, progress; shards: shard.sh).
#
#   sh tests/cli/bake.sh [-v] PATH/TO/envmap
#
# Prints "FAIL name: what differed" for each failing case and, last, the
# line "N passed, M failed"; exits 1 if any failed. Works from any
# directory (a relative binary path is taken relative to the current one);
# the scenes and test data are found relative to this script. -v prints
# the measured figures on stderr as "note:" lines.
#
# Sizes are small (face 8..33, spp <= 64): the whole script takes about a
# second with the normal build on 2 cores, and a few with a sanitizer one.
# Generated scenes (the furnace box, the direct-light floor, ...) are
# written into the temporary directory.

set -u

HERE=$(cd "$(dirname "$0")" && pwd) || exit 2
# shellcheck source=tests/cli/lib.sh
. "$HERE/lib.sh"
start bake "$@"
DATA=$HERE/../data
SCENES=$HERE/../../scenes
ROOM=$SCENES/lecture-room.obj
CITY=$DATA/city.exr
need "$ROOM" "$SCENES/lecture-room.mtl" "$CITY"
F='--float --compression none' # exact outputs
NEAR='--filter nearest'

# ---- helpers ----

# rgb MAP VECTOR [LOOKUP ARGS]: "r g b" of `lookup MAP VECTOR` in $rgb
# (empty and $setup noted on trouble).
rgb() {
	r_map=$1 r_vec=$2
	shift 2
	rgb=
	"$BIN" lookup "$r_map" "$@" "$r_vec" </dev/null >"$T/lk" 2>"$T/lk-err"
	r_rc=$?
	if [ "$r_rc" != 0 ]; then
		setup="$setup; lookup $(basename "$r_map") $r_vec exit $r_rc: $(show "$T/lk-err")"
		return 1
	fi
	rgb=$(awk -F '\t' 'NR == 1 { print $6, $7, $8 }' "$T/lk")
}

# near_rgb GOT WANT REL: every channel within REL (relative) of WANT.
near_rgb() {
	[ -n "$1" ] || return 1
	awk -v g="$1" -v w="$2" -v r="$3" 'BEGIN { n = split(g, G, " "); split(w, W, " ")
		if (n != 3) exit 1
		for (i = 1; i <= 3; i++) { d = G[i] - W[i]; if (d < 0) d = -d
			m = W[i] < 0 ? -W[i] : W[i]; if (d > r * m) exit 1 }
		exit 0 }' </dev/null
}

# expect_rgb NAME GOT WANT [REL]: a case: GOT equals WANT ("r g b"), as
# numbers, exactly or within REL relative.
expect_rgb() {
	why=$setup
	if [ -z "$2" ]; then
		why="$why; nothing looked up"
	elif ! near_rgb "$2" "$3" "${4:-0}"; then
		why="$why; got $2, want $3${4:+ within $4}"
	fi
	result "$1" "$why"
}

# usage_err ERE: stderr is "envmap: <ERE>" and "try 'envmap bake --help'".
usage_err() {
	E=$1 awk 'NR == 1 { ok = $0 ~ ("^envmap: .*" ENVIRON["E"]) }
		NR == 2 { ok2 = $0 == "try '\''envmap bake --help'\''" }
		END { exit !(ok && ok2 && NR == 2) }' "$T/err"
}

# has_line ERE: some line of stderr matches ERE.
has_line() { grep -Eq "$1" "$T/err"; }

# box FILE A E [REVERSE]: a closed cube of side 2 around the origin, 12
# triangles facing inward (outward with REVERSE), every face Kd A, Ke E.
box() {
	b_name=$(basename "$1" .obj)
	printf 'newmtl m\nKd %s %s %s\nKe %s %s %s\n' "$2" "$2" "$2" "$3" "$3" "$3" \
		>"$(dirname "$1")/$b_name.mtl"
	{
		printf 'mtllib %s.mtl\n' "$b_name"
		printf 'v %s\n' '-1 -1 -1' '1 -1 -1' '1 1 -1' '-1 1 -1' \
			'-1 -1 1' '1 -1 1' '1 1 1' '-1 1 1'
		echo 'usemtl m'
		if [ -z "${4-}" ]; then
			printf 'f %s\n' '1 2 3' '1 3 4' '5 8 7' '5 7 6' '1 5 6' '1 6 2' \
				'4 3 7' '4 7 8' '1 4 8' '1 8 5' '2 6 7' '2 7 3'
		else
			printf 'f %s\n' '3 2 1' '4 3 1' '7 8 5' '6 7 5' '6 5 1' '2 6 1' \
				'7 3 4' '8 7 4' '8 4 1' '5 8 1' '7 6 2' '3 7 2'
		fi
	} >"$1"
}

# ==== 1. albedo: every layout sees each wall's Kd at the wall's centre ====
#
# From the origin, every direction within about 26.6 degrees of an axis
# reaches that axis's wall alone (scenes/README.md), and each Kd is a
# multiple of 1/8, exact in float: a nearest lookup of the texel on the
# axis gives the Kd exactly, however many (identical) samples the texel
# averaged. For sphere and angular, -Z is the rim (a singular point, or
# an enormous texel); they are looked up 15 degrees off -Z instead, where
# a sphere texel at side 128 spans about 8..22 degrees off the axis.
KD_PX='0.75 0.125 0.125'
KD_NX='0.125 0.75 0.125'
KD_PY='0.875 0.875 0.875'
KD_NY='0.5 0.5 0.5'
KD_PZ='0.125 0.125 0.75'
KD_NZ='0.75 0.75 0.125'
OFF_NZ=0.258819,0,-0.965926 # 15 degrees off -Z, towards +X

#      layout       size  spp
LAYOUTS='hcross      16    9
vcross      16    1
hstrip      16    4
vstrip      16    9
faces       16    9
sphere      128   1
latlong     16    9
angular     32    9
octahedral  32    9
exr-latlong 16    9
exr-cube    16    9'

while read -r L S P <&3; do
	setup=
	case $L in
	faces) out=$T/alb-faces_%s.exr ;;
	*) out=$T/alb-$L.exr ;;
	esac
	must bake "$ROOM" --shade albedo --to "$L" --size "$S" --spp "$P" $F -o "$out"
	nz=0,0,-1
	case $L in sphere | angular) nz=$OFF_NZ ;; esac
	for w in "px 1,0,0 $KD_PX" "nx -1,0,0 $KD_NX" "py 0,1,0 $KD_PY" \
		"ny 0,-1,0 $KD_NY" "pz 0,0,1 $KD_PZ" "nz $nz $KD_NZ"; do
		set -- $w
		name=$1 vec=$2
		shift 2
		s0=$setup
		rgb "$out" "$vec" $NEAR
		expect_rgb "albedo-$L-$name" "$rgb" "$*"
		setup=$s0
	done
done 3<<EOF
$LAYOUTS
EOF

# ==== 2. a cross bake and a sphere bake agree in direction space ====
# Albedo: edges are the only difference (both anti-aliased by the 16
# stratified samples; diff samples both on a common cube). Measured:
# hcross 32 against sphere 64 30.05 dB, against sphere 128 37.34 dB; a
# sphere baked from another point (1,0.5,1) 16.05 dB. Bounds 2 dB under.
setup=
must bake "$ROOM" --shade albedo --to hcross --size 32 --spp 16 $F -o "$T/cs-cross.exr" &&
	must bake "$ROOM" --shade albedo --to sphere --size 64 --spp 16 $F -o "$T/cs-sphere.exr" &&
	psnr "$T/cs-cross.exr" "$T/cs-sphere.exr"
cs=$psnr
note "albedo hcross 32 vs sphere 64: $cs dB"
why=$setup
true_that "${cs:-0} >= 28" || why="$why; PSNR ${cs:-?} dB, want >= 28"
result cross-vs-sphere-64 "$why"
setup=
must bake "$ROOM" --shade albedo --to sphere --size 128 --spp 16 $F -o "$T/cs-sphere128.exr" &&
	psnr "$T/cs-cross.exr" "$T/cs-sphere128.exr"
cs128=$psnr
note "albedo hcross 32 vs sphere 128: $cs128 dB"
why=$setup
true_that "${cs128:-0} >= 35" || why="$why; PSNR ${cs128:-?} dB, want >= 35"
result cross-vs-sphere-128 "$why"
# ... and a wrong bake is far below: the same room seen from elsewhere
setup=
must bake "$ROOM" --shade albedo --origin 1,0.5,1 --to sphere --size 64 --spp 16 $F \
	-o "$T/cs-moved.exr" && psnr "$T/cs-cross.exr" "$T/cs-moved.exr"
note "albedo hcross 32 vs sphere 64 from 1,0.5,1: $psnr dB"
why=$setup
true_that "${psnr:-99} < ${cs:-0} - 6" || why="$why; a moved probe scores ${psnr:-?} dB, against ${cs:-?} dB"
result cross-vs-sphere-moved-is-worse "$why"

# ==== 3. path: the furnace test ====
# A closed box, Kd = a and Ke = e everywhere: the radiance is e / (1 - a)
# in every direction. --rr-depth 2 makes Russian roulette do most of the
# work. Baked into a latlong (every texel covered) of 32x16 at 64 spp.
# Measured over seeds 1..11: a = 0.5: mean_radiance 1.9892..2.0029, texels
# 1.66..2.48; a = 0.8: 4.944..5.039, texels 3.49..7.02. Bounds: the mean
# within 2% (a = 0.5) and 3% (a = 0.8), every texel within -30%..+35%
# and -40%..+60%.
furnace() { # NAME A E WANT MEAN_REL LO HI
	setup=
	box "$T/$1.obj" "$2" "$3"
	must bake "$T/$1.obj" --to latlong --size 16 --spp 64 --rr-depth 2 $F -o "$T/$1.exr"
	run info --json "$T/$1.exr"
	m=$(jarr mean_radiance "$T/out")
	lo=$(jobj r min "$T/out")
	hi=$(jobj r max "$T/out")
	note "furnace a=$2 e=$3 (want $4): mean_radiance $m, texels ${lo:-?}..${hi:-?}"
	why=$setup
	near_rgb "$m" "$4 $4 $4" "$5" || why="$why; mean_radiance ${m:-?}, want $4 within $5"
	result "$1-mean" "$why"
	why=$setup
	true_that "${lo:-0} >= $4 * $6 && ${hi:-1e9} <= $4 * $7" ||
		why="$why; texels ${lo:-?}..${hi:-?}, want $4 x $6..$7"
	result "$1-texels" "$why"
}
furnace furnace-05 0.5 1 2 0.02 0.7 1.35
furnace furnace-08 0.8 1 5 0.03 0.6 1.6
# The same box at --rr-depth 8: as good
setup=
must bake "$T/furnace-05.obj" --to latlong --size 16 --spp 16 --rr-depth 8 $F -o "$T/furnace-b8.exr"
run info --json "$T/furnace-b8.exr"
m=$(jarr mean_radiance "$T/out")
note "furnace a=0.5 e=1, 16 spp, --rr-depth 8: mean_radiance $m"
why=$setup
near_rgb "$m" "2 2 2" 0.02 || why="$why; mean_radiance ${m:-?}, want 2 within 0.02"
result furnace-05-rr-depth-8 "$why"

# ==== 4. path: direct light with an analytic answer ====
# A floor (Kd 0.5, facing up) at y = 0, a 0.2 x 0.2 light (Ke 100, Kd 0,
# facing down) at y = 2 over its centre, black background, the probe at
# 0,1,0 between them. Looking straight down, the radiance is Kd / pi * E,
# E = L * integral of h^2 / r^4 over the light (computed below by the
# midpoint rule); looking straight up, the light itself: 100. hcross face
# 17, so the centre texel (+-0.06 m on the floor and on the light) is on
# the axis and inside the light. Measured with a floor of half-width 4:
# 0.158439 against 0.158626 analytic.
#
# The floor's size should not matter (nothing but the floor and the light
# is lit), but the shadow ray of next-event estimation ends 1e-4 of the
# distance short of the light while its origin moves off the surface by
# 1e-5 of the scene's extent: from a floor of half-width 100 (extent 200,
# offset 2 mm), a light 2 m away is hit by its own shadow ray and never
# counted; the floor is black (0). The large floor expects the right answer.
EDIRECT=$(awk 'BEGIN { n = 400; w = 0.1; h = 2; L = 100; s = 0; d = 2 * w / n
	for (i = 0; i < n; i++) for (j = 0; j < n; j++) {
		x = -w + (i + 0.5) * d; y = -w + (j + 0.5) * d; r2 = x * x + y * y + h * h
		s += h * h / (r2 * r2) }
	printf "%.6f", L * s * d * d }')
WANT_FLOOR=$(awk "BEGIN { printf \"%.6f\", 0.5 / 3.14159265358979 * $EDIRECT }")
note "direct light: E at the floor centre $EDIRECT, floor radiance $WANT_FLOOR"
printf 'newmtl floor\nKd 0.5 0.5 0.5\nnewmtl light\nKd 0 0 0\nKe 100 100 100\n' >"$T/direct.mtl"
direct_scene() { # FILE HALF-WIDTH
	{
		echo 'mtllib direct.mtl'
		printf 'v %s\n' "-$2 0 -$2" "$2 0 -$2" "$2 0 $2" "-$2 0 $2" \
			'-0.1 2 -0.1' '0.1 2 -0.1' '0.1 2 0.1' '-0.1 2 0.1'
		printf 'usemtl floor\nf 1 4 3 2\nusemtl light\nf 5 6 7 8\n'
	} >"$1"
}
for hw in 4 100; do
	setup=
	direct_scene "$T/direct$hw.obj" $hw
	must bake "$T/direct$hw.obj" --origin 0,1,0 --to hcross --size 17 --spp 64 $F -o "$T/direct$hw.exr"
	s0=$setup
	rgb "$T/direct$hw.exr" 0,-1,0 $NEAR
	note "direct light, floor half-width $hw: floor $rgb (analytic $WANT_FLOOR)"
	expect_rgb "direct-floor-$hw" "$rgb" "$WANT_FLOOR $WANT_FLOOR $WANT_FLOOR" 0.05
	setup=$s0
	rgb "$T/direct$hw.exr" 0,1,0 $NEAR
	expect_rgb "direct-light-$hw" "$rgb" "100 100 100"
done
# off the axis, the floor falls off as the analytic integral says: the
# texel 0.3 m out (its centre in the +X -Z quadrant of the -Y face)
setup=
rgb "$T/direct4.exr" 0.3,-1,0 $NEAR
x=$(awk -F '\t' '{ print $2 }' "$T/lk")
off=$(awk -F '\t' '{ print ($2 - 0.5) * 2 }' "$T/lk") # face s -> floor x at distance 1
WANT_OFF=$(awk -v x0="${off:-0.3}" 'BEGIN { n = 200; w = 0.1; h = 2; L = 100; s = 0; d = 2 * w / n
	for (i = 0; i < n; i++) for (j = 0; j < n; j++) {
		x = -w + (i + 0.5) * d - x0; y = -w + (j + 0.5) * d; r2 = x * x + y * y + h * h
		s += h * h / (r2 * r2) }
	printf "%.6f", 0.5 / 3.14159265358979 * L * s * d * d }')
note "direct light 0.3 m off the centre (texel s $x): $rgb (analytic $WANT_OFF)"
expect_rgb direct-floor-off-axis "$rgb" "$WANT_OFF $WANT_OFF $WANT_OFF" 0.05

# ... and next to the light, where the sampler counts it in closed form
# (light.h): the same light 0.1 m over a floor (nearer than its longest
# edge), the probe 2 cm above the floor. The light is seen from the ray
# origin, 1e-5 of the scene's extent (8 m) off the floor: h = 0.09992.
# Unshadowed, the floor is exact but for the texel's footprint (4e-5):
# the closed form leaves no noise. With a black quad at half height over
# x > 0 (x 0..0.2), the floor's centre sees exactly half of the light (by
# symmetry): the shadow rays estimate what the closed form must lose,
# within 4 standard errors (--error-out) of the analytic value; and the
# same light cut into 18 triangles (more than 8: no closed form, the
# plain estimator weighted by MIS) agrees with it within 4 of theirs.
ENEAR=$(awk 'BEGIN { n = 400; w = 0.1; h = 0.1 - 8e-5; L = 100; s = 0; d = 2 * w / n
	for (i = 0; i < n; i++) for (j = 0; j < n; j++) {
		x = -w + (i + 0.5) * d; y = -w + (j + 0.5) * d; r2 = x * x + y * y + h * h
		s += h * h / (r2 * r2) }
	printf "%.6f", L * s * d * d }')
WANT_NEAR=$(awk "BEGIN { printf \"%.6f\", 0.5 / 3.14159265358979 * $ENEAR }")
WANT_HALF=$(awk "BEGIN { printf \"%.6f\", 0.5 / 3.14159265358979 * $ENEAR / 2 }")
note "next to the light: E at the floor centre $ENEAR, floor radiance $WANT_NEAR, half shadowed $WANT_HALF"
printf 'newmtl floor\nKd 0.5 0.5 0.5\nnewmtl light\nKd 0 0 0\nKe 100 100 100\nnewmtl black\nKd 0 0 0\n' >"$T/near.mtl"
# near_scene FILE SHADOW(no|half|full) CUTS: the light as CUTS x CUTS quads
near_scene() {
	{
		echo 'mtllib near.mtl'
		printf 'v %s\n' '-4 0 -4' '4 0 -4' '4 0 4' '-4 0 4' \
			'0 0.05 -0.2' '0.2 0.05 -0.2' '0.2 0.05 0.2' '0 0.05 0.2'
		printf 'usemtl floor\nf 1 4 3 2\n'
		case $2 in
		half) printf 'usemtl black\nf 5 6 7 8\n' ;;
		full) printf 'v %s\n' '-0.2 0.05 -0.2' '0.2 0.05 -0.2' '0.2 0.05 0.2' '-0.2 0.05 0.2'
			printf 'usemtl black\nf 9 10 11 12\n' ;;
		esac
		echo 'usemtl light'
		awk -v n="$3" 'BEGIN { d = 0.2 / n
			for (j = 0; j < n; j++) for (i = 0; i < n; i++) {
				x = -0.1 + i * d; z = -0.1 + j * d
				printf "v %g 0.1 %g\nv %g 0.1 %g\nv %g 0.1 %g\nv %g 0.1 %g\nf -4 -3 -2 -1\n",
					x, z, x + d, z, x + d, z + d, x, z + d } }'
	} >"$1"
}
# near_bake NAME SHADOW CUTS SPP FACE: $rgb and $se (its standard error)
# at the floor's centre (FACE odd: a texel on the axis; 5 is 3 mm of floor
# either side, where the half shadow's change is odd and averages out)
near_bake() {
	near_scene "$T/near-$1.obj" "$2" "$3"
	must bake "$T/near-$1.obj" --origin 0,0.02,0 --to hcross --size "$5" --spp "$4" $F \
		-o "$T/near-$1.exr" --error-out "$T/near-$1-se.exr"
	rgb "$T/near-$1-se.exr" 0,-1,0 $NEAR
	se=$(echo "$rgb" | cut -d' ' -f1)
	rgb "$T/near-$1.exr" 0,-1,0 $NEAR
}
setup=
near_bake lit no 1 16 17
note "next to the light, unshadowed: floor $rgb (analytic $WANT_NEAR)"
expect_rgb near-light-floor-lit "$rgb" "$WANT_NEAR $WANT_NEAR $WANT_NEAR" 0.0002
setup=
near_bake half half 1 4096 5
half=$(echo "$rgb" | cut -d' ' -f1) half_se=$se
tol=$(awk -v s="${se:-1}" -v w="$WANT_HALF" 'BEGIN { print 4 * s / w }')
note "next to the light, half shadowed: floor $rgb, standard error $se (analytic $WANT_HALF)"
expect_rgb near-light-floor-half-shadowed "$rgb" "$WANT_HALF $WANT_HALF $WANT_HALF" "$tol"
# ... and with the black quad over the whole light (x, z -0.2..0.2), the
# floor's centre is in its full shadow: 0, exactly (no light reaches it by
# any path), although its closed form counts the light: every shadow
# sample takes it all away again, being drawn by the cosine exactly
setup=
near_bake full full 1 256 5
note "next to the light, in its full shadow: floor $rgb"
expect_rgb near-light-floor-full-shadow-exact "$(echo "$rgb" | awk '{ for (i = 1; i <= 3; i++) $i = ($i < 1e-9 && $i > -1e-9) ? 0 : $i; print }')" "0 0 0"
setup=
near_bake split half 3 4096 5
tol=$(awk -v s="${se:-1}" -v t="${half_se:-1}" -v w="${half:-1}" 'BEGIN { print 4 * sqrt(s * s + t * t) / w }')
note "the same, the light in 18 triangles (no closed form): floor $rgb, standard error $se"
expect_rgb near-light-closed-form-against-plain "$rgb" "$half $half $half" "$tol"

# ==== 5. determinism ====
setup=
must bake "$ROOM" --to hcross --size 16 --spp 16 --threads 1 $F -o "$T/det1.exr" &&
	must bake "$ROOM" --to hcross --size 16 --spp 16 --threads 2 $F -o "$T/det2.exr" &&
	must bake "$ROOM" --to hcross --size 16 --spp 16 --threads 2 --seed 2 $F -o "$T/det3.exr"
why=$setup
cmp -s "$T/det1.exr" "$T/det2.exr" || why="$why; --threads 1 and --threads 2 differ"
result determinism-threads "$why"
why=$setup
cmp -s "$T/det2.exr" "$T/det3.exr" && why="$why; --seed 2 gives the same bytes as --seed 1"
result determinism-seed-changes "$why"
setup=
must bake "$ROOM" --to sphere --size 32 --spp 9 --threads 1 $F -o "$T/det4.exr" &&
	must bake "$ROOM" --to sphere --size 32 --spp 9 --threads 2 $F -o "$T/det5.exr"
why=$setup
cmp -s "$T/det4.exr" "$T/det5.exr" || why="$why; sphere: --threads 1 and --threads 2 differ"
result determinism-threads-sphere "$why"

# ==== 6. normal and distance AOVs ====
# One sample per texel lies at the texel's centre; at face 33 the centre
# texel looks along the axis: the distance is the wall's, exactly.
setup=
must bake "$ROOM" --shade distance --to hcross --size 33 --spp 1 $F -o "$T/dist.exr"
for w in "px 1,0,0 2" "py 0,1,0 1.5" "ny 0,-1,0 1.5" "nz 0,0,-1 2"; do
	set -- $w
	s0=$setup
	rgb "$T/dist.exr" "$2" $NEAR
	expect_rgb "distance-$1" "$rgb" "$3 $3 $3"
	setup=$s0
done
setup=
must bake "$ROOM" --shade normal --to hcross --size 33 --spp 1 $F -o "$T/nrm.exr"
for w in "px 1,0,0 -1 0 0" "py 0,1,0 0 -1 0" "pz 0,0,1 0 0 -1"; do
	set -- $w
	n=$1 v=$2
	shift 2
	s0=$setup
	rgb "$T/nrm.exr" "$v" $NEAR
	expect_rgb "normal-$n" "$rgb" "$*"
	setup=$s0
done
# a miss: distance inf (an open scene: one floor quad)
printf 'v -1 -1 -1\nv 1 -1 -1\nv 1 -1 1\nv -1 -1 1\nf 1 4 3 2\n' >"$T/floor.obj"
setup=
must bake "$T/floor.obj" --origin 0,0,0 --shade distance --to hcross --size 9 --spp 1 $F -o "$T/fdist.exr"
rgb "$T/fdist.exr" 0,1,0 $NEAR
expect_rgb distance-miss-is-inf "$(echo "$rgb" | sed 's/inf/1e999/g')" "1e999 1e999 1e999"

# ==== 7. bad scenes and usage errors ====
KEEP=$T/keep.exr
setup=
must bake "$ROOM" --shade albedo --to hcross --size 4 -o "$KEEP"
[ -n "$setup" ] && echo "bake.sh: cannot make keep.exr: ${setup#; }" >&2
fresh_od() {
	rm -rf "$T/od"
	mkdir "$T/od" && cp "$KEEP" "$T/od/keep.exr"
}
od_intact() { # ...and the scene files EXTRA...
	od_why=
	cmp -s "$KEEP" "$T/od/keep.exr" || od_why="; existing output keep.exr changed"
	l=$(ls -A "$T/od" | tr '\n' ' ')
	want=$(printf '%s\n' keep.exr "$@" | sort | tr '\n' ' ')
	l=$(ls -A "$T/od" | sort | tr '\n' ' ')
	[ "$l" = "$want" ] || od_why="$od_why; output directory holds: $l"
	[ -z "$od_why" ]
}
# bad_scene NAME FILE ERE: baking $T/od/FILE into $T/od/out.exr exits 1
# with one error line naming FILE, and leaves no output.
bad_scene() {
	(cd "$T/od" && "$BIN" bake "$2" --to hcross --size 4 -o out.exr </dev/null >"$T/out" 2>"$T/err")
	rc=$?
	why=
	[ "$rc" = 1 ] || why="$why; exit $rc, want 1"
	one_err "$2" "$3" || why="$why; stderr $(show "$T/err")"
	[ -s "$T/out" ] && why="$why; stdout $(show "$T/out")"
	if [ -e "$T/od/$2" ]; then od_intact "$2"; else od_intact; fi || why="$why$od_why"
	result "$1" "$why"
}
fresh_od
bad_scene bad-missing-file missing.obj "^envmap: 'missing.obj': no such file"
fresh_od
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 9\n' >"$T/od/x.obj"
bad_scene bad-face-index x.obj "^envmap: 'x.obj':5: .*(index|range)"
fresh_od
: >"$T/od/empty.obj"
bad_scene bad-empty empty.obj "triangles"
fresh_od
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\n# no faces\n' >"$T/od/nofaces.obj"
bad_scene bad-no-triangles nofaces.obj "triangles"
fresh_od
head -c 4096 "$BIN" >"$T/od/garbage.obj"
bad_scene bad-binary garbage.obj "binary|NUL|not a text"
fresh_od
awk 'BEGIN { srand(7); for (i = 0; i < 3000; i++) printf "%c", 1 + int(rand() * 254) }' >"$T/od/noise.obj"
(cd "$T/od" && "$BIN" bake noise.obj --to hcross --size 4 -o out.exr </dev/null >"$T/out" 2>"$T/err")
rc=$?
why=
[ "$rc" = 1 ] || why="$why; exit $rc, want 1"
# (random text may give warnings first, one per unknown statement kind)
tail -n 1 "$T/err" | grep -q "^envmap: 'noise.obj'" || why="$why; last line of stderr not an error: $(show "$T/err")"
grep -v "^envmap: warning: " "$T/err" | awk 'END { exit NR != 1 }' || why="$why; not one error line: $(show "$T/err")"
od_intact noise.obj || why="$why$od_why"
result bad-noise "$why"

# warnings: missing MTL, missing texture: exit 0 and a map
fresh_od
printf 'mtllib nope.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl q\nf 1 2 3\n' >"$T/od/m.obj"
(cd "$T/od" && "$BIN" bake m.obj --origin 0.2,0.2,1 --shade albedo --to hcross --size 4 -o out.exr </dev/null >"$T/out" 2>"$T/err")
rc=$?
why=
[ "$rc" = 0 ] || why="$why; exit $rc, want 0"
has_line "^envmap: warning: 'm.obj':1: .*nope.mtl" || why="$why; no warning naming nope.mtl: $(show "$T/err")"
[ -s "$T/od/out.exr" ] || why="$why; no output"
result warn-missing-mtl "$why"
fresh_od
printf 'newmtl q\nKd 1 1 1\nmap_Kd nope.png\n' >"$T/od/t.mtl"
printf 'mtllib t.mtl\nv -10 -10 0\nv 10 -10 0\nv 0 10 0\nvt 0 0\nusemtl q\nf 1/1 2/1 3/1\n' >"$T/od/t.obj"
(cd "$T/od" && "$BIN" bake t.obj --origin 0,0,1 --shade albedo --to hcross --size 9 $F -o out.exr </dev/null >"$T/out" 2>"$T/err")
rc=$?
why=
[ "$rc" = 0 ] || why="$why; exit $rc, want 0"
has_line "^envmap: warning: .*nope.png" || why="$why; no warning naming nope.png: $(show "$T/err")"
[ -s "$T/od/out.exr" ] || why="$why; no output"
result warn-missing-texture "$why"
# ... and the plain colour is used: Kd 1, seen straight on
setup=
rgb "$T/od/out.exr" 0,0,-1 $NEAR
expect_rgb warn-missing-texture-plain-colour "$rgb" "1 1 1"
# --quiet silences the warnings
(cd "$T/od" && "$BIN" bake t.obj --quiet --origin 0,0,1 --to hcross --size 4 -o out2.exr </dev/null >"$T/out" 2>"$T/err")
rc=$?
why=
[ "$rc" = 0 ] || why="$why; exit $rc, want 0"
[ -s "$T/err" ] && why="$why; stderr $(show "$T/err")"
result warn-quiet "$why"

# the origin inside a closed box (faces outward): the inside warning
box "$T/closed.obj" 0.5 0 reverse
run bake "$T/closed.obj" --shade albedo --to hcross --size 4 -o "$T/closed.exr"
why=
[ "$rc" = 0 ] || why="$why; exit $rc, want 0"
has_line "^envmap: warning: .*inside geometry" || why="$why; no inside warning: $(show "$T/err")"
result warn-inside-geometry "$why"
# ... and none from inside the inward-facing furnace box
run bake "$T/furnace-05.obj" --shade albedo --to hcross --size 4 -o "$T/closed2.exr"
why=
[ "$rc" = 0 ] || why="$why; exit $rc, want 0"
[ -s "$T/err" ] && why="$why; stderr $(show "$T/err")"
result no-warning-inside-room "$why"
# no emitters, black background, path: the black-map warning
run bake "$T/floor.obj" --origin 0,0,0 --to hcross --size 4 -o "$T/black.exr"
why=
[ "$rc" = 0 ] || why="$why; exit $rc, want 0"
has_line "^envmap: warning: .*black" || why="$why; no black-map warning: $(show "$T/err")"
result warn-black-map "$why"
# ... not with a background
run bake "$T/floor.obj" --origin 0,0,0 --background 1,1,1 --to hcross --size 4 -o "$T/black2.exr"
why=
[ "$rc" = 0 ] || why="$why; exit $rc, want 0"
[ -s "$T/err" ] && why="$why; stderr $(show "$T/err")"
result no-black-warning-with-background "$why"

# usage errors: exit 2, the usage message, no output
usage_case() { # NAME ERE ARGS...
	u_name=$1 u_ere=$2
	shift 2
	rm -f "$T/u.exr"
	run bake "$@"
	why=
	[ "$rc" = 2 ] || why="$why; exit $rc, want 2"
	usage_err "$u_ere" || why="$why; stderr $(show "$T/err")"
	[ -e "$T/u.exr" ] && why="$why; an output was written"
	result "$u_name" "$why"
}
usage_case usage-no-scene 'no scene' --to hcross -o "$T/u.exr"
usage_case usage-bad-shade "'foo'" "$ROOM" --shade foo --to hcross -o "$T/u.exr"
usage_case usage-spp-0 "'0'" "$ROOM" --spp 0 --to hcross -o "$T/u.exr"
usage_case usage-spp-2p20-1 "'1048577'" "$ROOM" --spp 1048577 --to hcross -o "$T/u.exr"
usage_case usage-origin-2 "'1,2'" "$ROOM" --origin 1,2 --to hcross -o "$T/u.exr"
usage_case usage-bounces-0 "'0'" "$ROOM" --bounces 0 --to hcross -o "$T/u.exr"
usage_case usage-two-scenes "bake takes one scene" "$ROOM" "$ROOM" --to hcross -o "$T/u.exr"
# a bad background map is a failure (exit 1) with no output
run bake "$ROOM" --background "$T/nope.exr" --to hcross --size 4 -o "$T/u.exr"
why=
[ "$rc" = 1 ] || why="$why; exit $rc, want 1"
one_err "$T/nope.exr" "no such file" || why="$why; stderr $(show "$T/err")"
[ -e "$T/u.exr" ] && why="$why; an output was written"
result bad-background-map "$why"

# ==== 8. backgrounds ====
# albedo: an open scene (the floor quad 1 m below) sees the colour above
setup=
must bake "$T/floor.obj" --origin 0,0,0 --shade albedo --background 0.25,0.5,2 --to hcross \
	--size 9 --spp 4 $F -o "$T/bg.exr"
s0=$setup
rgb "$T/bg.exr" 0,1,0 $NEAR
expect_rgb background-colour-up "$rgb" "0.25 0.5 2"
setup=$s0
rgb "$T/bg.exr" 1,0.2,0 $NEAR
expect_rgb background-colour-side "$rgb" "0.25 0.5 2"
setup=$s0
rgb "$T/bg.exr" 0,-1,0 $NEAR
expect_rgb background-floor-down "$rgb" "0.8 0.8 0.8" # the default grey
# path: the floor (no material: the default grey, Kd 0.8) under a white
# sky sees the sky alone over its upper hemisphere: radiance Kd x 1.
setup=
must bake "$T/floor.obj" --origin 0,0,0 --background 1,1,1 --to hcross --size 9 --spp 64 $F -o "$T/bgp.exr"
s0=$setup
rgb "$T/bgp.exr" 0,-1,0 $NEAR
note "path, floor under a white sky: floor $rgb"
expect_rgb background-path-floor "$rgb" "0.8 0.8 0.8" 0.03
setup=$s0
rgb "$T/bgp.exr" 0,1,0 $NEAR
expect_rgb background-path-sky "$rgb" "1 1 1"
# --background MAP: a small quad far below. Straight up, the bake sees
# the HDRI's sky as lookup does (a bilinear point sample; the sky is
# smooth there: measured 0.1%). Elsewhere city.exr has detail finer than
# a texel of face 33, so the bake (64 samples over the texel) is compared
# with the same map converted to hcross 33 (area-filtered): texel by
# texel and as a whole (bound 40 dB). 64 Sobol samples, seeds 1-8:
# 49.3-49.9 dB, texels within 2.4%; 16 gave 44.5-45.6 dB but texels up
# to 4.1%, too near the 5% bound.
printf 'v -0.05 -100 -0.05\nv 0.05 -100 -0.05\nv 0.05 -100 0.05\nv -0.05 -100 0.05\nf 1 4 3 2\n' \
	>"$T/speck.obj"
setup=
must bake "$T/speck.obj" --origin 0,0,0 --background "$CITY" --to hcross --size 33 --spp 64 $F \
	-o "$T/bgm.exr" && must convert "$CITY" --to hcross --size 33 $F -o "$T/bgm-ref.exr"
s0=$setup
rgb "$CITY" 0,1,0
want=$rgb
rgb "$T/bgm.exr" 0,1,0 $NEAR
note "background city.exr at 0,1,0: bake $rgb, lookup $want"
expect_rgb background-map-up "$rgb" "$want" 0.03
for v in 1,0.3,0.2 -0.3,0.5,-1 0.5,-0.2,0.8; do
	setup=$s0
	rgb "$T/bgm-ref.exr" "$v" $NEAR
	want=$rgb
	rgb "$T/bgm.exr" "$v" $NEAR
	note "background city.exr at $v: bake $rgb, convert $want"
	expect_rgb "background-map-$v" "$rgb" "$want" 0.05
done
setup=$s0
psnr "$T/bgm.exr" "$T/bgm-ref.exr"
note "background city.exr: bake vs convert hcross 33: $psnr dB"
why=$setup
true_that "${psnr:-0} >= 40" || why="$why; PSNR ${psnr:-?} dB, want >= 40"
result background-map-vs-convert "$why"
# ... and with --background-from: the same map read as a latlong
setup=
must bake "$T/speck.obj" --origin 0,0,0 --background "$CITY" --background-from latlong \
	--to hcross --size 33 --spp 64 $F -o "$T/bgm2.exr"
why=$setup
cmp -s "$T/bgm.exr" "$T/bgm2.exr" || why="$why; --background-from latlong changes the bake"
result background-map-from "$why"

# ==== 9. budgets: --noise, --time, --error-out, progress ====
# --error-out against the closed form: on hcross 15 the texel along
# 0.8,0.6,0 straddles the edge of the red wall (G 0.125) and the white
# ceiling (G 0.875); its 64 samples, a share p on the ceiling (from the
# mean), have the standard error 0.75 sqrt(p (1 - p) / 63); a texel on
# the wall alone has none.
setup=
must bake "$ROOM" --shade albedo --to hcross --size 15 --spp 64 $F --error-out "$T/err.exr" \
	-o "$T/errm.exr"
s0=$setup
rgb "$T/errm.exr" 0.8,0.6,0 $NEAR
g=$(echo "$rgb" | awk '{ print $2 }')
want=$(awk -v g="${g:-0}" 'BEGIN { p = (g - 0.125) / 0.75; e = 0.75 * sqrt(p * (1 - p) / 63)
	printf "%.6g", e }')
rgb "$T/err.exr" 0.8,0.6,0 $NEAR
note "error of the edge texel: $rgb (closed form G $want, mean G $g)"
got=$(echo "$rgb" | awk '{ print $2 }')
why=$setup
true_that "${got:-0} > 0 && ${got:-0} >= $want * 0.9999 && ${got:-0} <= $want * 1.0001" ||
	why="$why; error G ${got:-?}, want $want"
result error-out-edge-closed-form "$why"
setup=$s0
rgb "$T/err.exr" 1,0,0 $NEAR
expect_rgb error-out-flat-zero "$rgb" "0 0 0"
run info --json "$T/err.exr"
why=
[ "$(jget layout "$T/out")" = hcross ] || why="$why; error image layout $(show "$T/out")"
result error-out-same-layout "$why"
# --noise: flat albedo texels (no variance) stop after the 16 samples of
# the first check, edges go to --spp
run bake "$ROOM" --shade albedo --to hcross --size 16 --spp 1024 --noise 0.01 --stats -o "$T/n.exr"
why=
[ "$rc" = 0 ] || why="$why; exit $rc: $(show "$T/err")"
spp=$(sed -n 's/.*, spp \([0-9]*\)\.\.\([0-9]*\) (mean \([0-9.]*\).*/\1 \2 \3/p' "$T/err")
note "--noise 0.01, albedo: spp min max mean: $spp"
set -- $spp
[ "${1-}" = 16 ] && [ "${2-}" = 1024 ] && true_that "${3:-1e9} < 200" ||
	why="$why; spp min, max, mean '$spp', want 16, 1024, < 200"
result noise-flat-stops-edges-go-on "$why"
# ... and path: the error reached, from two seeds' estimates (each texel
# the difference of two, its variance twice the square of each's error),
# within the target. Measured 0.0405 against 0.05.
setup=
must bake "$ROOM" --to latlong --size 8 --spp 4096 --noise 0.05 --seed 1 $F -o "$T/ns1.exr" &&
	must bake "$ROOM" --to latlong --size 8 --spp 4096 --noise 0.05 --seed 2 $F -o "$T/ns2.exr"
sphere_dirs 400 >"$T/dirs"
"$BIN" lookup "$T/ns1.exr" --filter nearest <"$T/dirs" >"$T/l1" 2>/dev/null
"$BIN" lookup "$T/ns2.exr" --filter nearest <"$T/dirs" >"$T/l2" 2>/dev/null
rse=$(paste "$T/l1" "$T/l2" | awk -F '\t' '{ a = 0.2126 * $6 + 0.7152 * $7 + 0.0722 * $8
	b = 0.2126 * $15 + 0.7152 * $16 + 0.0722 * $17; if (a + b <= 0) next
	d = 2 * (a - b) / (a + b); s += d * d / 2; n++ } END { if (n) printf "%.4g", sqrt(s / n) }')
note "--noise 0.05, path: relative error reached $rse"
why=$setup
true_that "${rse:-1} <= 0.05 && ${rse:-0} > 0.005" || why="$why; relative error ${rse:-?}, want <= 0.05"
result noise-error-within-target "$why"
# --time: stops at the budget and writes what it reached
run bake "$ROOM" --to latlong --size 16 --spp 1048576 --time 0.3 --stats -o "$T/t.exr"
why=
[ "$rc" = 0 ] || why="$why; exit $rc: $(show "$T/err")"
[ -s "$T/t.exr" ] || why="$why; no output"
grep -q "spp [1-9][0-9]*\.\.[0-9]* (mean [0-9.]*, out of time)" "$T/err" ||
	why="$why; no spp reached in $(show "$T/err")"
tr=$(sed -n 's/.*trace \([0-9.]*\) s.*/\1/p' "$T/err")
true_that "${tr:-9} < 2" || why="$why; traced ${tr:-?} s for a 0.3 s budget"
result time-budget "$why"
# --progress into a file: whole lines, rising, the last 100% at the
# run's rate
run bake "$ROOM" --to latlong --size 16 --spp 64 --progress -o "$T/pg.exr"
why=
[ "$rc" = 0 ] || why="$why; exit $rc"
tr -d '\n' <"$T/err" | grep -q "$(printf '\r')" && why="$why; a carriage return in $(show "$T/err")"
awk '!/^envmap: bake: [0-9]+%  [0-9.]+ Mrays\/s  / { bad = 1 }
	{ p = $3 + 0; if (p < last) bad = 1; last = p }
	END { exit bad || last != 100 || $0 !~ / [0-9.]+ s$/ }' "$T/err" ||
	why="$why; progress lines $(show "$T/err")"
result progress-into-a-file "$why"
usage_case usage-noise-negative "'-1'" "$ROOM" --noise -1 --to hcross -o "$T/u.exr"
usage_case usage-noise-0 "'0'" "$ROOM" --noise 0 --to hcross -o "$T/u.exr"
usage_case usage-time-0 "'0'" "$ROOM" --time 0 --to hcross -o "$T/u.exr"
usage_case usage-time-nan "'nan'" "$ROOM" --time nan --to hcross -o "$T/u.exr"
usage_case usage-error-out-same "own" "$ROOM" --error-out "$T/u.exr" --to hcross -o "$T/u.exr"

echo "$pass passed, $fail failed"
[ "$fail" = 0 ]
