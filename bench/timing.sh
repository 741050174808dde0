# bench/timing.sh: the helpers every bench script sources (after setting
# top): timing (wall times are whole processes, output discarded), and
# where the workspace's shared/ is.
now() { date +%s.%N; }
# best TIMES...: the smallest
best() { printf '%s\n' "$@" | sort -g | head -1; }
# wall CMD...: seconds for one run
wall() { t0=$(now); "$@" >/dev/null 2>&1; t1=$(now); awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f", b - a }'; }
# best3 CMD...: the best of three runs
best3() { a=$(wall "$@"); b=$(wall "$@"); c=$(wall "$@"); best "$a" "$b" "$c"; }
# shared_dir: the workspace's shared/ (peers, tools, data) beside the
# repository, or, for a clone made elsewhere (mktemp), beside the clone's
# origin when that is a local directory.
shared_dir() {
	for s_dir in "$top/../shared" "$(git -C "$top" remote get-url origin 2>/dev/null)/../shared"; do
		[ -d "$s_dir" ] && { (cd "$s_dir" && pwd); return 0; }
	done
	echo "$top/../shared"
}
