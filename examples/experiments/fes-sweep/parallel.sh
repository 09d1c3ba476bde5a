#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# parallel.sh -- the sweep on one many-core machine with GNU parallel: every
# run target (make list) in its own make, N at a time, then the summary.
# The same targets and files as `make -j N`, so the same summary bytes.
#   sh parallel.sh [-j N] [VAR=VALUE ...]      (the Makefile's variables)
# N defaults to the number of cores.  Exit 1 when a run fails (GNU parallel
# stops starting new ones: --halt soon,fail=1) or parallel is missing.
set -eu
HERE=$(cd "$(dirname "$0")" && pwd)
J=$(nproc 2>/dev/null || echo 1)
if [ "${1:-}" = -j ]; then J=$2; shift 2; fi
command -v parallel > /dev/null 2>&1 || { echo "parallel.sh: GNU parallel is not installed (Debian: apt-get install parallel)" >&2; exit 1; }
make -s -f "$HERE/Makefile" "$@" list |
	parallel --will-cite --halt soon,fail=1 -j "$J" -q make -s -f "$HERE/Makefile" "$@" {}
make -s -f "$HERE/Makefile" "$@"
