#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# run.sh -- the benchmarks (make bench).  Each prints its figures; this
# script notes the machine's load before each one.
cd "$(dirname "$0")/.." || exit 1
load() { printf '## load average: %s (cores: %s)\n' "$(cut -d' ' -f1-3 /proc/loadavg)" "$(nproc)"; }
for b in "$MSK_BENCH"/bench_*; do
	[ -x "$b" ] || continue
	load
	case $(basename "$b") in
	bench_simulate) "$b" 10 ;;   # 10 s of the full default model
	bench_fmu) "$b" "$MSK_BENCH/../fmu/pkg" 2 ;;
	*) "$b" ;;
	esac || echo "bench: $(basename "$b") failed"
done
for b in bench/bench_*.sh; do
	[ -f "$b" ] || continue
	load
	sh "$b" || echo "bench: $(basename "$b") failed"
done
