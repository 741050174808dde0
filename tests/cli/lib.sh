# tests/cli/lib.sh: helpers shared by the CLI test scripts (sourced);
# `start` sets up what the others use (BIN, T, verbose, the counters).

# start NAME ARGS...: the scripts' command line, [-v] PATH/TO/envmap:
# sets verbose and BIN (absolute), makes the temporary directory T (removed
# on exit) and zeroes the counters.
start() {
	s_name=$1
	shift
	verbose=false
	if [ "${1-}" = -v ]; then
		verbose=true
		shift
	fi
	if [ $# -ne 1 ]; then
		echo "usage: sh tests/cli/$s_name.sh [-v] PATH/TO/envmap" >&2
		exit 2
	fi
	case $1 in
	/*) BIN=$1 ;;
	*) BIN=$(pwd)/$1 ;;
	esac
	if [ ! -x "$BIN" ]; then
		echo "$s_name.sh: '$BIN': not an executable" >&2
		exit 2
	fi
	T=$(mktemp -d "${TMPDIR:-/tmp}/envmap-$s_name.XXXXXX") || exit 2
	trap 'chmod -R u+w "$T" 2>/dev/null; rm -rf "$T"' EXIT
	trap 'exit 130' HUP INT TERM
	pass=0
	fail=0
}

# need FILE...: test data that must be there.
need() {
	for n_f in "$@"; do
		if [ ! -r "$n_f" ]; then
			echo "$s_name.sh: '$n_f': test data missing" >&2
			exit 2
		fi
	done
}

note() { if $verbose; then echo "note: $*" >&2; fi; }
skip() { echo "skip: $*" >&2; }

# One line summary of a file: tabs as \t, CR as \r, newlines as \n.
show() {
	awk 'BEGIN { s = "" }
	{ gsub(/\t/, "\\t"); gsub(/\r/, "\\r"); s = s $0 "\\n" }
	END { if (length(s) > 200) s = substr(s, 1, 200) "..."; printf "\"%s\"", s }' "$1"
}

result() { # NAME WHY: WHY is empty for a pass, else "; what; what..."
	if [ -z "$2" ]; then
		pass=$((pass + 1))
	else
		fail=$((fail + 1))
		printf 'FAIL %s: %s\n' "$1" "${2#; }"
	fi
}

# run ARGS...: "$BIN" ARGS with stdin /dev/null; sets rc, $T/out, $T/err.
run() {
	"$BIN" "$@" </dev/null >"$T/out" 2>"$T/err"
	rc=$?
}

# must ARGS...: a setup step that has to work; a failure is reported by
# the case that uses it (through $setup).
must() {
	"$BIN" "$@" </dev/null >/dev/null 2>"$T/setup-err"
	s_rc=$?
	[ "$s_rc" = 0 ] || setup="$setup; setup 'envmap $*' exit $s_rc: $(show "$T/setup-err")"
	return "$s_rc"
}

# true_that 'AWK CONDITION': exit status of the condition, numbers inlined.
true_that() { awk "BEGIN { exit !($1) }" </dev/null; }

# one_err NAME ERE [AFTER]: stderr ($T/err) is exactly one line, starting
# with "envmap: 'NAME'" (then AFTER, literally) and matching ERE.
one_err() {
	P="envmap: '$1'${3-}" E=$2 awk 'NR == 1 { ok = index($0, ENVIRON["P"]) == 1 && $0 ~ ENVIRON["E"] }
		END { exit !(ok && NR == 1) }' "$T/err"
}

# psnr A B [DIFF ARGS]: tone-mapped PSNR of diff --json in $psnr, the
# JSON in $T/dj; empty (and $setup noted) on trouble (exit 2).
psnr() {
	p_a=$1 p_b=$2
	shift 2
	psnr=
	"$BIN" diff "$p_a" "$p_b" --json "$@" </dev/null >"$T/dj" 2>"$T/dj-err"
	p_rc=$?
	if [ "$p_rc" -gt 1 ] || ! psnr=$(jget psnr_tonemapped "$T/dj"); then
		psnr=
		setup="$setup; diff $(basename "$p_a") $(basename "$p_b") exit $p_rc: $(show "$T/dj-err")"
		return 1
	fi
}

# jget KEY FILE: the scalar value of "KEY" in one-line JSON (strings
# without their quotes); fails if the key is absent.
jget() {
	K="\"$1\": " awk '{ i = index($0, ENVIRON["K"]); if (!i) exit 1
		s = substr($0, i + length(ENVIRON["K"]))
		if (s ~ /^"/) { s = substr(s, 2); sub(/".*/, "", s) } else sub(/[,}].*/, "", s)
		print s; found = 1; exit }
		END { exit !found }' "$2"
}

# jarr KEY FILE: the numbers of the array "KEY": [...], space-separated.
jarr() {
	K="\"$1\": [" awk '{ i = index($0, ENVIRON["K"]); if (!i) exit 1
		s = substr($0, i + length(ENVIRON["K"])); sub(/\].*/, "", s)
		gsub(/,/, " ", s); print s; found = 1; exit }
		END { exit !found }' "$2"
}

# jobj KEY SUB FILE: the number "SUB" inside the object "KEY": {...}.
jobj() {
	K="\"$1\": {" S="\"$2\": " awk '{ i = index($0, ENVIRON["K"]); if (!i) exit 1
		s = substr($0, i + length(ENVIRON["K"])); sub(/}.*/, "", s)
		j = index(s, ENVIRON["S"]); if (!j) exit 1
		s = substr(s, j + length(ENVIRON["S"])); sub(/,.*/, "", s)
		print s; found = 1; exit }
		END { exit !found }' "$3"
}


# sphere_dirs N: N unit directions of a Fibonacci sphere, one "x y z" a
# line: evenly spread, so lookups along them visit every region of a map.
sphere_dirs() {
	awk -v n="$1" 'BEGIN { for (i = 0; i < n; i++) { z = 1 - (2 * i + 1) / n
		r = sqrt(1 - z * z); p = i * 2.39996322972865332
		printf "%.6f %.6f %.6f\n", r * cos(p), z, r * sin(p) } }'
}
