#!/bin/sh
# shellcheck disable=SC2086 # $SMALL_TO, $BAKE_TO and $HC are split into words on purpose
# tests/cli/faults.sh: fault injection (issue 5, reliability): a full
# disk, unwritable targets, SIGINT and SIGTERM in the middle of a write,
# two processes writing one file, and a reader that closes its pipe early.
# Whatever happens, an output is either the old file or a complete new
# one: never partial, never a mix, and no temporary file is left behind.
#
#   sh tests/cli/faults.sh [-v] PATH/TO/envmap
#
# Prints "FAIL name: what differed" for each failing case, then "N faults
# injected, M outputs lost" and "N passed, M failed"; exits 1 if any
# failed. Cases that need root (mknod, mount) print a "skip:" line
# without it. CI runs as root, where chmod does not stop a write: the
# read-only targets are a read-only tmpfs and /proc.
#
# As root, -o /dev/full is tried on a copy of the device node in the
# temporary directory, never on /dev/full itself: a regression that
# renamed a file over the target would otherwise replace the system's
# /dev/full.

set -u

HERE=$(cd "$(dirname "$0")" && pwd) || exit 2
# shellcheck source=tests/cli/lib.sh
. "$HERE/lib.sh"
start faults "$@"
DATA=$HERE/../data
SCENES=$HERE/../../scenes
SMALL=$DATA/city_128x64_dwab.exr
CITY=$DATA/city.exr
BOX=$SCENES/cornell-box.obj
need "$SMALL" "$CITY" "$BOX" "$SCENES/cornell-box.mtl"

# The tmpfs of section 1 is unmounted before the temporary directory goes.
MNT=
trap 'if [ -n "$MNT" ]; then umount "$MNT" 2>/dev/null; fi
	chmod -R u+w "$T" 2>/dev/null; rm -rf "$T"' EXIT

ROOT=false
[ "$(id -u)" = 0 ] && ROOT=true
SMALL_TO='--to hcross --size 8'          # a small, quick output
BAKE_TO='--to hcross --size 8 --shade albedo'
faults=0
lost=0

# ---- helpers ----

# one_err SUBJECT ERE: stderr is exactly one line, "envmap: 'SUBJECT'"
# (literally) and then text matching ERE.
one_err() {
	P="envmap: '$1'" E=$2 awk '{ n++; ok = index($0, ENVIRON["P"]) == 1 &&
		substr($0, length(ENVIRON["P"]) + 1) ~ ENVIRON["E"] }
		END { exit !(ok && n == 1) }' "$T/err"
}

# tmp_in DIR: some temporary file of envmap's (.NAME.tmp-XXXXXX) is in DIR.
tmp_in() {
	for t_f in "$1"/.*.tmp-*; do
		[ -e "$t_f" ] && return 0
	done
	return 1
}

# fault_done WHY: counts one injected fault; an output lost (a changed
# existing file, a partial or mixed output, a temporary file left) is
# counted when WHY names one (it holds "lost:").
fault_done() {
	faults=$((faults + 1))
	case $1 in *lost:*) lost=$((lost + 1)) ;; esac
}

# intact DIR FILE REF...: FILE in DIR is byte for byte REF (or absent if
# REF is -), and DIR holds no temporary file; else $i_why says what.
intact() {
	i_why=
	if [ "$3" = - ]; then
		[ -e "$1/$2" ] && i_why="$i_why; lost: $2 was created"
	else
		cmp -s "$3" "$1/$2" || i_why="$i_why; lost: $2 changed"
	fi
	tmp_in "$1" && i_why="$i_why; lost: temporary file left: $(cd "$1" && echo .*.tmp-*)"
	[ -z "$i_why" ]
}

# write_fails NAME DIR FILE REF SUBJECT ERE -- ARGS: ARGS exits 1 with
# one line naming SUBJECT; FILE in DIR stays REF (- for absent) and no
# temporary file is left.
write_fails() {
	w_name=$1 w_dir=$2 w_file=$3 w_ref=$4 w_subj=$5 w_ere=$6
	shift 6
	[ "$1" = -- ] && shift
	run "$@"
	why=
	[ "$rc" = 1 ] || why="$why; exit $rc, want 1"
	one_err "$w_subj" "$w_ere" || why="$why; stderr $(show "$T/err")"
	intact "$w_dir" "$w_file" "$w_ref" || why="$why$i_why"
	fault_done "$why"
	result "$w_name" "$why"
	note "$w_name: exit $rc, stderr $(show "$T/err")"
}

# ---- references ----
setup=
must convert "$SMALL" $SMALL_TO -o "$T/keep.exr"
KEEP=$T/keep.exr
if [ -n "$setup" ]; then
	echo "faults.sh: cannot make the references: ${setup#; }" >&2
	exit 2
fi

# ==== 1. a full disk ====
#
# /dev/full: every write fails with ENOSPC. Writing into a device is
# done in place, with no temporary file (a rename over the node would
# replace it), so the node must still be a character device afterwards.
if $ROOT; then
	mkdir "$T/dev"
	if mknod "$T/dev/full" c 1 7 2>/dev/null; then
		FULL=$T/dev/full
	else
		FULL=
		skip "disk-full-dev: root, but mknod failed (no copy of /dev/full to write to)"
	fi
else
	FULL=/dev/full
fi
if [ -n "$FULL" ]; then
	for f in exr png hdr; do
		write_fails "disk-full-dev-convert-$f" "$(dirname "$FULL")" nosuch - "$FULL" \
			'no space left on device$' -- convert "$SMALL" $SMALL_TO --format $f -o "$FULL"
		[ -c "$FULL" ] || result "disk-full-dev-$f-node-kept" "; $FULL is no longer a device"
	done
	write_fails disk-full-dev-bake "$(dirname "$FULL")" nosuch - "$FULL" \
		'no space left on device$' -- bake "$BOX" $BAKE_TO --format exr -o "$FULL"
	why=
	[ -c "$FULL" ] || why="; $FULL is no longer a device"
	result disk-full-dev-node-kept "$why"
fi
# stdout on /dev/full (a redirection: safe as root too)
"$BIN" convert "$SMALL" $SMALL_TO --format exr -o - </dev/null >/dev/full 2>"$T/err"
rc=$?
why=
[ "$rc" = 1 ] || why="$why; exit $rc, want 1"
one_err - 'no space left on device$' || why="$why; stderr $(show "$T/err")"
fault_done "$why"
result disk-full-stdout-convert "$why"
"$BIN" info "$SMALL" </dev/null >/dev/full 2>"$T/err"
rc=$?
why=
[ "$rc" = 1 ] || why="$why; exit $rc, want 1"
one_err stdout 'write error: no space left on device$' || why="$why; stderr $(show "$T/err")"
fault_done "$why"
result disk-full-stdout-info "$why"

# A 64 KiB tmpfs: the data fills it part way through the write.
if ! $ROOT; then
	skip "disk-full-tmpfs, read-only-tmpfs: not root (no mount)"
else
	MNT=$(mktemp -d "$T/tmpfs.XXXXXX") || exit 2
	if ! mount -t tmpfs -o size=64k envmap-faults "$MNT" 2>"$T/mount-err"; then
		skip "disk-full-tmpfs, read-only-tmpfs: mount failed: $(show "$T/mount-err")"
		rmdir "$MNT"
		MNT=
	fi
fi
if [ -n "$MNT" ]; then
	BIG='--to hcross --size 256'
	for f in exr png hdr; do
		case $f in
		exr) opt='--compression none' ;;
		png) opt='--png-level 0' ;;
		hdr) opt= ;;
		esac
		# a new target: not created
		write_fails "disk-full-tmpfs-new-$f" "$MNT" "new.$f" - "$MNT/new.$f" \
			'no space left on device$' -- convert "$CITY" $BIG $opt -o "$MNT/new.$f"
		# an existing target: intact
		cp "$KEEP" "$MNT/keep.$f"
		cp "$KEEP" "$T/keep-ref"
		write_fails "disk-full-tmpfs-existing-$f" "$MNT" "keep.$f" "$T/keep-ref" "$MNT/keep.$f" \
			'no space left on device$' -- convert "$CITY" $BIG $opt -o "$MNT/keep.$f"
		rm -f "$MNT/keep.$f"
	done
	cp "$KEEP" "$MNT/baked.exr"
	write_fails disk-full-tmpfs-bake "$MNT" baked.exr "$KEEP" "$MNT/baked.exr" \
		'no space left on device$' -- bake "$BOX" --to hcross --size 64 --shade albedo \
		--compression none -o "$MNT/baked.exr"
	rm -f "$MNT/baked.exr"
	# the six faces: an old set stays whole when the new one does not fit
	setup=
	must convert "$SMALL" --to faces --size 8 -o "$MNT/sky_%s.exr"
	mkdir "$T/sky-old"
	cp "$MNT"/sky_*.exr "$T/sky-old/"
	run convert "$CITY" --to faces --size 40 --compression none -o "$MNT/sky_%s.exr"
	why=$setup
	[ "$rc" = 1 ] || why="$why; exit $rc, want 1"
	grep -Eq "^envmap: '$MNT/sky_(px|nx|py|ny|pz|nz)\.exr': no space left on device$" "$T/err" &&
		[ "$(wc -l <"$T/err")" -eq 1 ] || why="$why; stderr $(show "$T/err")"
	for t in px nx py ny pz nz; do
		cmp -s "$T/sky-old/sky_$t.exr" "$MNT/sky_$t.exr" || why="$why; lost: sky_$t.exr changed (a mixed set)"
	done
	tmp_in "$MNT" && why="$why; lost: temporary files left"
	fault_done "$why"
	result disk-full-tmpfs-faces-set "$why"
	rm -f "$MNT"/sky_*.exr

	# ==== 2a. a read-only file system (stops root too) ====
	cp "$KEEP" "$MNT/ro.exr"
	if mount -o remount,ro "$MNT" 2>"$T/mount-err"; then
		write_fails read-only-tmpfs-existing "$MNT" ro.exr "$KEEP" "$MNT/ro.exr" \
			'read-only file system$' -- convert "$SMALL" $SMALL_TO -o "$MNT/ro.exr"
		write_fails read-only-tmpfs-new "$MNT" new.exr - "$MNT/new.exr" \
			'read-only file system$' -- bake "$BOX" $BAKE_TO -o "$MNT/new.exr"
		write_fails read-only-tmpfs-faces "$MNT" sky_px.exr - "$MNT/sky_px.exr" \
			'read-only file system$' -- convert "$SMALL" --to faces --size 8 -o "$MNT/sky_%s.exr"
	else
		skip "read-only-tmpfs: remount failed: $(show "$T/mount-err")"
	fi
	umount "$MNT" && rmdir "$MNT" && MNT=
fi

# ==== 2. unwritable targets ====
mkdir "$T/w"
: >"$T/w/plain"
mkdir "$T/w/adir"
write_fails no-such-directory "$T/w" nodir - "$T/w/nodir/out.exr" \
	'no such file or directory$' -- convert "$SMALL" $SMALL_TO -o "$T/w/nodir/out.exr"
write_fails parent-is-a-file "$T/w" plain/out.exr - "$T/w/plain/out.exr" \
	'not a directory$' -- convert "$SMALL" $SMALL_TO -o "$T/w/plain/out.exr"
write_fails target-is-a-directory "$T/w" adir/x - "$T/w/adir" \
	'is a directory$' -- bake "$BOX" $BAKE_TO --format exr -o "$T/w/adir"
write_fails faces-no-such-directory "$T/w" nodir - "$T/w/nodir/sky_px.exr" \
	'no such file or directory$' -- convert "$SMALL" --to faces --size 8 -o "$T/w/nodir/sky_%s.exr"
# /proc takes no new files, whoever asks
write_fails read-only-proc /proc envmap-faults.exr - /proc/envmap-faults.exr \
	'.' -- convert "$SMALL" $SMALL_TO -o /proc/envmap-faults.exr
write_fails read-only-proc-bake /proc envmap-faults.exr - /proc/envmap-faults.exr \
	'.' -- bake "$BOX" $BAKE_TO -o /proc/envmap-faults.exr
if ! $ROOT; then
	# without root, a directory without write permission is enough
	mkdir "$T/w/ro"
	chmod 555 "$T/w/ro"
	write_fails read-only-directory "$T/w/ro" out.exr - "$T/w/ro/out.exr" \
		'permission denied$' -- convert "$SMALL" $SMALL_TO -o "$T/w/ro/out.exr"
	chmod 755 "$T/w/ro"
fi

# ==== 3. SIGINT and SIGTERM in the middle of a long write ====
#
# The command is started in the background and signalled as soon as its
# temporary file appears (the output is streamed, so the file exists for
# the whole resampling or tracing): it must exit 130 or 143, remove the
# temporary file and leave the target absent or as it was. The work is
# made long (a 4096 face, a 512 face at 64 spp) so that it cannot finish
# first.

# interrupt NAME SIG DIR FILE REF -- ARGS
interrupt() {
	s_name=$1 s_sig=$2 s_dir=$3 s_file=$4 s_ref=$5
	shift 5
	[ "$1" = -- ] && shift
	case $s_sig in INT) s_want=130 ;; TERM) s_want=143 ;; esac
	"$BIN" "$@" </dev/null >"$T/out" 2>"$T/err" &
	s_pid=$!
	why=
	i=0
	while ! tmp_in "$s_dir" && [ "$i" -lt 600 ] && kill -0 "$s_pid" 2>/dev/null; do
		sleep 0.05
		i=$((i + 1))
	done
	tmp_in "$s_dir" || why="$why; no temporary file appeared in $((i / 20)) s"
	kill -s "$s_sig" "$s_pid" 2>/dev/null
	wait "$s_pid"
	rc=$?
	[ "$rc" = "$s_want" ] || why="$why; exit $rc, want $s_want"
	[ -s "$T/err" ] && why="$why; stderr $(show "$T/err")"
	intact "$s_dir" "$s_file" "$s_ref" || why="$why$i_why"
	fault_done "$why"
	result "$s_name" "$why"
	note "$s_name: signalled after $((i * 50)) ms, exit $rc"
}

LONG_CONVERT="convert $CITY --to hcross --size 4096"
LONG_BAKE="bake $BOX --to hcross --size 512 --spp 64"
mkdir "$T/s"
for sig in INT TERM; do
	interrupt "sig$sig-convert-new" $sig "$T/s" out.exr - -- $LONG_CONVERT -o "$T/s/out.exr"
	cp "$KEEP" "$T/s/keep.exr"
	interrupt "sig$sig-convert-existing" $sig "$T/s" keep.exr "$KEEP" -- $LONG_CONVERT -o "$T/s/keep.exr"
	interrupt "sig$sig-bake-new" $sig "$T/s" out.exr - -- $LONG_BAKE -o "$T/s/out.exr"
	interrupt "sig$sig-bake-existing" $sig "$T/s" keep.exr "$KEEP" -- $LONG_BAKE -o "$T/s/keep.exr"
	rm -f "$T/s/keep.exr"
done
# the faces: interrupted at any face, the old set stays whole
setup=
must convert "$SMALL" --to faces --size 8 -o "$T/s/sky_%s.exr"
mkdir "$T/s-old"
cp "$T/s"/sky_*.exr "$T/s-old/"
interrupt sigINT-faces INT "$T/s" sky_px.exr "$T/s-old/sky_px.exr" -- \
	convert "$CITY" --to faces --size 2048 -o "$T/s/sky_%s.exr"
why=$setup
for t in px nx py ny pz nz; do
	cmp -s "$T/s-old/sky_$t.exr" "$T/s/sky_$t.exr" || why="$why; lost: sky_$t.exr changed (a mixed set)"
done
result sigINT-faces-set-whole "$why"

# ==== 4. two processes writing the same output at once ====
#
# Two converts of different exposure to one path, started together: the
# file is then exactly one of the two complete results (references made
# separately), never a mix, and no temporary file is left. The output is
# about 100 KB, so the writes overlap.
RACE='--to hcross --size 64'
setup=
must convert "$SMALL" $RACE --exposure 1 -o "$T/race-a.exr" &&
	must convert "$SMALL" $RACE --exposure -1 -o "$T/race-b.exr"
mkdir "$T/r"
r_a=0 r_b=0
race_a() {
	"$BIN" convert "$SMALL" $RACE --exposure 1 -o "$T/r/race.exr" </dev/null >/dev/null 2>"$T/err-a" &
	p_a=$!
}
race_b() {
	"$BIN" convert "$SMALL" $RACE --exposure -1 -o "$T/r/race.exr" </dev/null >/dev/null 2>"$T/err-b" &
	p_b=$!
}
# (which one starts first alternates, so that each wins some rounds)
for round in 1 2 3 4 5 6; do
	case $round in
	1 | 3 | 5) race_a && race_b ;;
	*) race_b && race_a ;;
	esac
	wait "$p_a"
	rc_a=$?
	wait "$p_b"
	rc_b=$?
	why=$setup
	[ "$rc_a" = 0 ] && [ "$rc_b" = 0 ] || why="$why; exits $rc_a and $rc_b, want 0"
	[ -s "$T/err-a" ] || [ -s "$T/err-b" ] && why="$why; stderr $(show "$T/err-a") $(show "$T/err-b")"
	if cmp -s "$T/r/race.exr" "$T/race-a.exr"; then
		r_a=$((r_a + 1))
	elif cmp -s "$T/r/race.exr" "$T/race-b.exr"; then
		r_b=$((r_b + 1))
	else
		why="$why; lost: race.exr is neither complete result"
	fi
	tmp_in "$T/r" && why="$why; lost: temporary file left"
	fault_done "$why"
	result "race-round-$round" "$why"
done
note "race: $r_a rounds ended with the first writer's file, $r_b with the second's"

# ==== 5. the reader closes the pipe early ====
#
# `envmap lookup ... | head -1` over many vectors: envmap ends quietly
# with 141 (SIGPIPE; it catches the signal, so also when the parent
# ignores it), nothing on stderr, and head gets its line.
awk 'BEGIN { for (i = 0; i < 100000; i++) print "1 0 0" }' </dev/null >"$T/many"
HC='lookup --layout hcross --size 4'
# pipe_case NAME LINES -- ARGS: ARGS with stdin $T/many | head -LINES
pipe_case() {
	p_name=$1 p_lines=$2
	shift 2
	[ "$1" = -- ] && shift
	{
		"$BIN" "$@" <"$T/many" 2>"$T/err"
		echo $? >"$T/status"
	} | head -n "$p_lines" >"$T/head"
	rc=$(cat "$T/status")
	why=
	[ "$rc" = 141 ] || why="$why; exit $rc, want 141"
	[ -s "$T/err" ] && why="$why; stderr $(show "$T/err")"
	n=$(wc -l <"$T/head" | tr -d ' ')
	[ "$n" = "$p_lines" ] || why="$why; head got $n lines, want $p_lines"
	fault_done "$why"
	result "$p_name" "$why"
}
pipe_case pipe-lookup-head 1 -- $HC
pipe_case pipe-lookup-map-head 3 -- lookup "$SMALL"
# with SIGPIPE ignored by the parent, the same
(
	trap '' PIPE
	pipe_case pipe-lookup-head-sigpipe-ignored 1 -- $HC
	echo "$pass $fail $faults $lost" >"$T/sub-counts"
)
read -r pass fail faults lost <"$T/sub-counts"
# an image on stdout, cut short
{
	"$BIN" convert "$CITY" --to hcross --size 512 --format exr -o - </dev/null 2>"$T/err"
	echo $? >"$T/status"
} | head -c 1000 >/dev/null
rc=$(cat "$T/status")
why=
[ "$rc" = 141 ] || why="$why; exit $rc, want 141"
[ -s "$T/err" ] && why="$why; stderr $(show "$T/err")"
fault_done "$why"
result pipe-convert-stdout-head "$why"
# ... and a bake's (400 KB: more than a pipe holds)
{
	"$BIN" bake "$BOX" --to hcross --size 64 --shade albedo --compression none --format exr \
		-o - </dev/null 2>"$T/err"
	echo $? >"$T/status"
} | head -c 100 >/dev/null
rc=$(cat "$T/status")
why=
[ "$rc" = 141 ] || why="$why; exit $rc, want 141"
[ -s "$T/err" ] && why="$why; stderr $(show "$T/err")"
fault_done "$why"
result pipe-bake-stdout-head "$why"

echo "$faults faults injected, $lost outputs lost"
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
