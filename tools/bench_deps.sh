#!/bin/sh
# Install what bench/ needs beyond tools/deps.sh: Debian's blender, whose
# Cycles is the peer of bench/bake_cycles.sh.  Only for `make bench`, never
# for make test (blender is large and no test may depend on it).
# tools/deps.sh does the installing (apt-get, root or sudo, or it prints
# the command); exit 1 if blender is still missing.
#
#   sh tools/bench_deps.sh
set -u
command -v blender >/dev/null 2>&1 && exit 0
sh "$(dirname "$0")/deps.sh" blender || exit 1
command -v blender >/dev/null 2>&1
