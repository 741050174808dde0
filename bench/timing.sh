# bench/timing.sh: the timing helpers every bench script sources (after
# setting top); wall times are whole processes, output discarded.
now() { date +%s.%N; }
# best TIMES...: the smallest
best() { printf '%s\n' "$@" | sort -g | head -1; }
# wall CMD...: seconds for one run
wall() { t0=$(now); "$@" >/dev/null 2>&1; t1=$(now); awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f", b - a }'; }
# best3 CMD...: the best of three runs
best3() { a=$(wall "$@"); b=$(wall "$@"); c=$(wall "$@"); best "$a" "$b" "$c"; }
