#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# bench_momentarm.sh -- wall time of `momentarm -A` (the 88 muscles over every free
# coordinate they cross, 1 deg grid) for the whole process: best of 5, target < 50 ms;
# beside it, in the same run and alternating with it, the baseline of one moment arm
# (`momentarm -j knee_angle_r -r 0:0:1 -M bflh_r`: the process start and the model
# load), so the sweep's own cost and the ratio do not depend on the machine's load.
# Needs MSK_BIN and MSK_SHAREDIR (make bench sets them).
B=${MSK_BIN:?}
ms() { t0=$(date +%s%N); "$@" > /dev/null || return 1; t1=$(date +%s%N); echo $(( (t1 - t0) / 1000000 )); }
best=; base=
for i in 1 2 3 4 5; do
	a=$(ms "$B/momentarm" -A) || { echo "bench_momentarm: momentarm -A failed" >&2; exit 1; }
	b=$(ms "$B/momentarm" -j knee_angle_r -r 0:0:1 -M bflh_r) || { echo "bench_momentarm: the baseline failed" >&2; exit 1; }
	if [ -z "$best" ] || [ "$a" -lt "$best" ]; then best=$a; fi
	if [ -z "$base" ] || [ "$b" -lt "$base" ]; then base=$b; fi
done
rows=$("$B/momentarm" -A | grep -vc '^#')
load=$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null)
verdict=ok; [ "$best" -lt 50 ] || verdict=SLOW
printf 'momentarm -A: best of 5 %d ms (target < 50 ms: %s), %d rows; baseline (start + model load + one moment arm) %d ms in the same run: the sweep %d ms, ratio %s; load %s\n' \
	"$best" "$verdict" "$rows" "$base" "$((best - base))" "$(awk -v a="$best" -v b="$base" 'BEGIN { printf "%.2f", (b > 0 ? a / b : 0) }')" "$load"
