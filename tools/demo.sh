#!/bin/sh
# demo.sh: the whole mission in one command (what `make demo` runs):
# bake the lecture's room into an hcross EXR and a sphere-map PNG with
# Embree, convert the cross to a sphere map, and look up the lecture's
# reflection vectors in all of them; then show the cross as the lecture
# does, on a mirror ball and a sheet of glossy and diffuse balls.
# usage: sh tools/demo.sh ./envmap [OUTDIR]
set -e

E=${1:-./envmap}
OUT=${2:-demo-out}
if [ ! -x "$E" ]; then
	echo "demo: '$E': not an executable envmap binary (run 'make' first)" >&2
	exit 1
fi
case $E in /*) ;; *) E=$(pwd)/$E ;; esac
top=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$OUT"

run() {
	echo "  \$ envmap $*"
	"$E" "$@" 2>&1 | sed 's/^/    /'
}

echo "envmap demo: the lecture's room (scenes/lecture-room.obj), seen from its centre."
echo
echo "1. Bake it with Embree, path-traced, into a horizontal cross (EXR, half):"
run bake "$top/scenes/lecture-room.obj" -o "$OUT/room-cross.exr" --to hcross \
	--size 128 --spp 16 --stats --quiet
echo
echo "2. ... and straight into the lecture's other layout, a sphere map (PNG, sRGB):"
run bake "$top/scenes/lecture-room.obj" -o "$OUT/room-sphere.png" --to sphere \
	--size 256 --spp 16 --stats --quiet
echo
echo "3. Convert the cross to a sphere map through direction space (anti-aliased):"
run convert "$OUT/room-cross.exr" -o "$OUT/room-sphere-from-cross.exr" --to sphere --stats
echo
echo "4. The lecture's reflection vectors R1 = (-0.24, 0, 0.97) and R2 = (-0.24, 0, -0.97)."
echo "   Each line: face s t col row r g b a (linear radiance there)."
echo "   In the cross: R1 lands on +Z (the blue wall) at s = 0.376289, t = 0.5:"
run lookup "$OUT/room-cross.exr" -- -0.24,0,0.97 -0.24,0,-0.97
echo "   In the baked sphere map (R1 at s = 0.439511, R2 at s = 0.003672, t = 0.5):"
run lookup "$OUT/room-sphere.png" -- -0.24,0,0.97 -0.24,0,-0.97
echo "   In the converted sphere map (the same directions, the same colours):"
run lookup "$OUT/room-sphere-from-cross.exr" -- -0.24,0,0.97 -0.24,0,-0.97
echo
echo "5. Compared in direction space, the converted sphere map is the cross, up to"
echo "   the sphere map's coarse rim (it squeezes the back hemisphere there):"
run diff "$OUT/room-cross.exr" "$OUT/room-sphere-from-cross.exr" --tolerance 25dB
echo
echo "6. Reflections without ray tracing again: the cross on a chrome ball (seen"
echo "   orthographically from +Z it is the sphere map), and a sheet of mirror,"
echo "   glossy and diffuse balls beside the cross:"
run render "$OUT/room-cross.exr" -o "$OUT/room-ball.png" --size 256x256 --tonemap aces --stats
run render "$OUT/room-cross.exr" -o "$OUT/room-sheet.png" --sheet --tonemap aces
echo
echo "Outputs are in $OUT/ (open them in any EXR/PNG viewer). 'man envmap' for more."
