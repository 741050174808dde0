#!/bin/sh
# bench/render.sh ENVMAP: issue 11's render targets, whole processes, best
# of 3 (other work shares the machine); the inputs are made here from
# ../shared/data's HDRIs (else tests/data's), upsampled to 2048x1024
# half-float latlongs (what HDRI sites ship as previews' sources):
#   1. a 1024x1024 preview, mirror and ggx 0.5: < 0.3 s each (with the
#      CPU seconds, which a loaded machine inflates less)
#   2. a --sheet of 8 HDRIs (the two maps at 4 yaws each): < 3 s
#   3. the split sum's own error: GGX balls at roughness 0.1, 0.25, 0.5,
#      0.75, 1 against --reference (Monte Carlo over the map, 4096
#      samples a pixel), and Lambert's, as diff's PSNR (the balls read as
#      sphere maps; tone-mapped and linear)
#   4. parallax: a mirror ball of radius 0.5 at (0.3, -0.2, 0.4) in
#      scenes/lecture-room.obj, the map baked there against --truth,
#      without and with --proxy set to the room's box
set -eu
top=$(cd "$(dirname "$0")/.." && pwd)
bin=$(cd "$(dirname "${1:-./envmap}")" && pwd)/$(basename "${1:-./envmap}")
. "$top/bench/timing.sh"
data=$(shared_dir)/data
[ -r "$data/city.exr" ] || data=$top/tests/data
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cd "$dir"

# cpu CMD...: user + system seconds of one run (what a loaded machine
# cannot inflate as much as the wall clock)
cpu() {
	/usr/bin/time -f '%U %S' -o cpu.txt "$@" >/dev/null 2>&1 || true
	awk '{ printf "%.3f", $1 + $2 }' cpu.txt
}
# psnr A B: "tone-mapped T dB, linear L dB" of two ortho balls
psnr() {
	"$bin" diff "$1" "$2" --from-a sphere --from-b sphere --json 2>/dev/null |
		awk '{ t = $0; sub(/.*"psnr_tonemapped": /, "", t); sub(/,.*/, "", t)
		       l = $0; sub(/.*"psnr": /, "", l); sub(/,.*/, "", l)
		       printf "tone-mapped %s dB, linear %s dB", t, l }'
}

for m in city courtyard; do
	for y in 0 90 180 270; do
		"$bin" convert "$data/$m.exr" -o "${m}_$y.exr" --to latlong --size 1024 \
			--rotate "$y" --filter bilinear --quiet
	done
done
echo "inputs: 2048x1024 half latlongs from city.exr and courtyard.exr; $(nproc) cores; best of 3"

echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"
for mat in mirror ggx:0.5; do
	set -- "$bin" render city_0.exr -o preview.png --size 1024x1024 --material "$mat" \
		--camera persp:40 --tonemap aces
	echo "1. 1024x1024 $mat preview (persp:40, PNG): $(best3 "$@") s (goal < 0.3 s); CPU $(cpu "$@") s, one thread $(cpu "$@" -j 1) s"
done

set -- "$bin" render ./*_*.exr --sheet -o sheet.png --tonemap aces
echo "2. --sheet of 8 HDRIs (256x256 balls): $(best3 "$@") s (goal < 3 s); CPU $(cpu "$@") s"

echo "3. split sum vs Monte Carlo (courtyard, 96x96 ortho balls, 4096 samples a pixel):"
"$bin" convert "$data/courtyard.exr" -o cy.exr --to latlong --size 512 --quiet
for mat in ggx:0.1 ggx:0.25 ggx:0.5 ggx:0.75 ggx:1 lambert; do
	"$bin" render cy.exr -o ss.exr --size 96x96 --material "$mat" --float --quiet
	"$bin" render cy.exr -o mc.exr --size 96x96 --material "$mat" --float --quiet \
		--reference --spp 4096
	echo "   $mat: $(psnr ss.exr mc.exr)"
done

echo "4. parallax, mirror ball r 0.5 at 0.3,-0.2,0.4 in lecture-room.obj (hcross 256 bake, 64 spp):"
P=0.3,-0.2,0.4
BALL="--origin $P --radius 0.5 --size 128x128 --float --quiet"
"$bin" bake "$top/scenes/lecture-room.obj" --origin "$P" -o probe.exr --to hcross --size 256 \
	--spp 64 --float --quiet
"$bin" render --truth "$top/scenes/lecture-room.obj" $BALL --spp 64 -o truth.exr
"$bin" render probe.exr $BALL -o plain.exr
"$bin" render probe.exr $BALL --proxy box:-2,-1.5,-2,2,1.5,2 -o proxy.exr
echo "   without --proxy: $(psnr truth.exr plain.exr)"
echo "   with --proxy box:-2,-1.5,-2,2,1.5,2: $(psnr truth.exr proxy.exr)"
