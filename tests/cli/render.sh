#!/bin/sh
# tests/cli/render.sh: end-to-end tests of envmap render: the lecture's
# identity (an orthographic mirror ball seen from +Z is the sphere map)
# on a real HDRI, the box proxy in an empty coloured room against the
# ray-traced truth, the Monte Carlo reference, sheets, thread
# independence, and bad input (exit status, nothing written).
#
#   sh tests/cli/render.sh [-v] PATH/TO/envmap
#
# Prints "FAIL name: what differed" for each failing case and, last,
# "N passed, M failed"; -v prints the measured PSNRs as "note:" lines.
# Rendered balls are compared with `envmap diff` read as sphere maps (an
# ortho view along -Z is one), the tone-mapped PSNR of diff --json.

set -u

HERE=$(cd "$(dirname "$0")" && pwd) || exit 2
# shellcheck source=tests/cli/lib.sh
. "$HERE/lib.sh"
start render "$@"
DATA=$HERE/../data
need "$DATA/city.exr" "$DATA/courtyard.exr" "$DATA/city_128x64_dwab.exr"
F='--float --compression none'
# ortho renders compare as sphere maps
S='--from-a sphere --from-b sphere'

# at_least NAME VALUE MIN: a case that passes when VALUE >= MIN.
at_least() {
	note "$1: $2 dB (at least $3)"
	if [ -n "$setup" ]; then
		result "$1" "$setup"
	elif [ -z "$2" ] || ! true_that "$2 >= $3"; then
		result "$1" "; $2 dB, expected at least $3"
	else
		result "$1" ""
	fi
}

# ---- the lecture's identity ----

for map in city courtyard; do
	setup=
	must render "$DATA/$map.exr" -o "$T/ball.exr" --camera ortho --material mirror \
		--size 256x256 $F &&
		must convert "$DATA/$map.exr" -o "$T/sphere.exr" --to sphere --size 256 $F &&
		psnr "$T/ball.exr" "$T/sphere.exr" $S
	# measured 48.5 dB (city), 51.6 dB (courtyard)
	at_least "identity: ortho mirror ball = convert --to sphere ($map)" "$psnr" 40
done

# ---- the proxy in an empty coloured box ----

# A room x -2..3, y 0..3, z -1..2, each wall emitting its own colour
# (no reflection: the truth is the walls' emission, exactly).
room() {
	cat >"$T/room.mtl" <<-EOF
	newmtl px
	Kd 0 0 0
	Ke 4 0.5 0.5
	newmtl nx
	Kd 0 0 0
	Ke 0.5 4 0.5
	newmtl py
	Kd 0 0 0
	Ke 3 3 3
	newmtl ny
	Kd 0 0 0
	Ke 0.5 0.5 0.5
	newmtl pz
	Kd 0 0 0
	Ke 0.5 0.5 4
	newmtl nz
	Kd 0 0 0
	Ke 4 4 0.5
	EOF
	cat >"$T/room.obj" <<-EOF
	mtllib room.mtl
	v -2 0 -1
	v 3 0 -1
	v 3 3 -1
	v -2 3 -1
	v -2 0 2
	v 3 0 2
	v 3 3 2
	v -2 3 2
	usemtl px
	f 2 3 7 6
	usemtl nx
	f 1 5 8 4
	usemtl py
	f 4 8 7 3
	usemtl ny
	f 1 2 6 5
	usemtl pz
	f 5 6 7 8
	usemtl nz
	f 1 4 3 2
	EOF
}
room
P=0.4,1.2,0.6
BALL="--origin $P --radius 0.9 --camera ortho --size 128x128 $F"
setup=
must bake "$T/room.obj" --origin "$P" --to hcross --size 256 -o "$T/probe.exr" $F &&
	must render --truth "$T/room.obj" $BALL --spp 1 -o "$T/truth.exr" &&
	must render "$T/probe.exr" $BALL -o "$T/plain.exr" &&
	must render "$T/probe.exr" $BALL --proxy box:-2,0,-1,3,3,2 -o "$T/proxy.exr" &&
	psnr "$T/truth.exr" "$T/plain.exr" $S
plain=$psnr
[ -n "$setup" ] || psnr "$T/truth.exr" "$T/proxy.exr" $S
# measured: 16.9 dB without the proxy, 33.5 dB with it (the rest is the
# walls' edges, sharp in the truth, filtered in the map)
at_least "proxy: box = the room, mirror ball vs --truth" "$psnr" 30
if [ -n "$plain" ] && [ -n "$psnr" ]; then
	at_least "proxy: gains over the plain lookup" "$(awk "BEGIN { print $psnr - $plain }")" 10
fi

# ---- the Monte Carlo reference and threads ----

# Lambert's split sum is exact (the irradiance): the Monte Carlo
# converges to it (measured 39.1 dB at 1024 samples, the rest noise). GGX's
# is not: what is left is the split sum's own error, 25.5 dB here
# (bench/render.sh reports it per roughness); 18 dB is there to catch a
# reference that is broken rather than merely different.
setup=
must convert "$DATA/courtyard.exr" --to latlong --size 64 -o "$T/cy64.exr" $F &&
	must render "$T/cy64.exr" -o "$T/ss.exr" --material lambert --size 64x64 $F &&
	must render "$T/cy64.exr" -o "$T/mc.exr" --material lambert --size 64x64 \
		--reference --spp 1024 $F &&
	psnr "$T/ss.exr" "$T/mc.exr" $S
at_least "reference: lambert split sum = Monte Carlo" "$psnr" 33
setup=
must render "$T/cy64.exr" -o "$T/ss.exr" --material ggx:0.5 --size 64x64 $F &&
	must render "$T/cy64.exr" -o "$T/mc.exr" --material ggx:0.5 --size 64x64 \
		--reference --spp 1024 $F &&
	psnr "$T/ss.exr" "$T/mc.exr" $S
at_least "reference: ggx 0.5 split sum near Monte Carlo" "$psnr" 18

setup=
why=
must render "$DATA/city_128x64_dwab.exr" -o "$T/j1.exr" --material ggx:0.5 --size 48x32 \
	--reference --spp 16 --camera persp:60 --view 30,10 -j 1 $F &&
	must render "$DATA/city_128x64_dwab.exr" -o "$T/j2.exr" --material ggx:0.5 --size 48x32 \
		--reference --spp 16 --camera persp:60 --view 30,10 -j 2 $F &&
	must render --truth "$T/room.obj" $BALL --material lambert --spp 4 -j 1 -o "$T/t1.exr" &&
	must render --truth "$T/room.obj" $BALL --material lambert --spp 4 -j 2 -o "$T/t2.exr"
cmp -s "$T/j1.exr" "$T/j2.exr" || why="; --reference differs with -j 1 and -j 2"
cmp -s "$T/t1.exr" "$T/t2.exr" || why="$why; --truth differs with -j 1 and -j 2"
result "threads: the same bytes with -j 1 and -j 2" "$setup$why"

# ---- sheets ----

setup=
why=
if must render "$DATA/city_128x64_dwab.exr" "$DATA/courtyard.exr" --sheet --size 64x64 \
	--tonemap aces -o "$T/sheet.png"; then
	magic=$(od -An -c -N4 "$T/sheet.png" | tr -d ' ')
	[ "$magic" = 211PNG ] || why="; not a PNG: starts '$magic'"
fi
result "sheet: two maps into one PNG" "$setup$why"

# ---- options nothing reads: a warning each, silenced by --quiet ----

M=$DATA/city_128x64_dwab.exr
U="--size 16x16 $F"
setup=
must render "$M" $U -o "$T/u0.exr"
u_setup=$setup
# unread OPT VALUE USERS: render with OPT VALUE and none of USERS exits 0
# with the one warning "OPT has no effect without USERS" and the bytes of
# a render without OPT; with -q, stderr is empty.
unread() {
	why=$u_setup
	run render "$M" $U "$1" "$2" -o "$T/u1.exr"
	[ "$rc" = 0 ] || why="$why; exit $rc"
	[ "$(cat "$T/err")" = "envmap: warning: render: $1 has no effect without $3" ] ||
		why="$why; stderr $(show "$T/err")"
	cmp -s "$T/u0.exr" "$T/u1.exr" || why="$why; $1 changed the image"
	run render "$M" $U "$1" "$2" -q -o "$T/u1.exr"
	[ "$rc" = 0 ] && [ ! -s "$T/err" ] || why="$why; -q: exit $rc, stderr $(show "$T/err")"
	result "unread: $1 without $3 warns" "$why"
}
unread --origin 1,2,3 "--truth or --proxy"
unread --radius 2 "--truth or --proxy"
unread --spp 4 "--truth or --reference"
# ... and no warning where something reads them
why=
run render "$M" $U --proxy box:-5,-5,-5,5,5,5 --origin 1,0,0 --radius 0.5 -o "$T/u1.exr"
[ "$rc" = 0 ] && [ ! -s "$T/err" ] || why="; --proxy: exit $rc, stderr $(show "$T/err")"
run render "$M" $U --reference --spp 4 -o "$T/u1.exr"
[ "$rc" = 0 ] && [ ! -s "$T/err" ] || why="$why; --reference: exit $rc, stderr $(show "$T/err")"
result "unread: no warning with --proxy or --reference" "$why"

# ---- bad input: the exit status, one message, nothing written ----

# bad EXIT ARGS...: envmap render ARGS exits EXIT with one "envmap:" line
# (and a hint for usage errors) and leaves no $T/bad.* behind.
bad() {
	b_want=$1
	shift
	rm -f "$T"/bad.*
	run render "$@"
	why=
	[ "$rc" = "$b_want" ] || why="; exit $rc, expected $b_want"
	head -1 "$T/err" | grep -q '^envmap: ' || why="$why; stderr $(show "$T/err")"
	[ -z "$(ls "$T" | grep '^bad\.')" ] || why="$why; wrote $(ls "$T" | grep '^bad\.')"
	result "bad input: render $*" "$why"
}
bad 2 "$M" -o "$T/bad.exr" --size 0x5
bad 2 "$M" -o "$T/bad.exr" --size 64
bad 2 "$M" -o "$T/bad.exr" --material ggx:2
bad 2 "$M" -o "$T/bad.exr" --material chrome
bad 2 "$M" -o "$T/bad.exr" --camera persp:180
bad 2 "$M" -o "$T/bad.exr" --camera persp:0
bad 2 "$M" -o "$T/bad.exr" --view 0,91
bad 2 "$M" -o "$T/bad.exr" --proxy box:1,0,0,0,1,1
bad 2 "$M" "$M" -o "$T/bad.exr"
bad 2 "$M" -o "$T/bad.exr" --truth "$T/room.obj" --reference
bad 1 "$M" -o "$T/bad.exr" --object "$T/no-such.obj"
bad 1 "$T/no-such.exr" -o "$T/bad.exr"
bad 1 -o "$T/bad.exr" --truth "$T/no-such.obj"

echo "render.sh: $pass passed, $fail failed"
[ "$fail" = 0 ]
