#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# bench_simulate_process.sh -- `simulate -f` over 1 s of the Fig. 15 run as a
# whole process (start, model, fitted paths from the cache, 1 s of
# simulation, output), best of 5 with a warm cache (target < 50 ms), beside
# the loop's own figure (simulate -v) and the cold start that builds the cache.
# Needs MSK_BIN and MSK_SHAREDIR (make bench sets them).
B=${MSK_BIN:?}
d=$(mktemp -d "${TMPDIR:-/tmp}/msk-bench.XXXXXX") || exit 1
trap 'rm -rf "$d"' EXIT INT TERM
export XDG_CACHE_HOME="$d/cache"
"$B/fesgen" -g hip-flexion -d 0.004 > "$d/in.tsv" || exit 1
ms() { echo $(( ($2 - $1) / 1000000 )); }
t0=$(date +%s%N); "$B/simulate" -f "$d/in.tsv" > /dev/null || exit 1; t1=$(date +%s%N)
cold=$(ms "$t0" "$t1")
best=
for i in 1 2 3 4 5; do
	t0=$(date +%s%N)
	"$B/simulate" -f -v "$d/in.tsv" > /dev/null 2> "$d/v.txt" || { echo "bench_simulate_process: simulate -f failed" >&2; exit 1; }
	t1=$(date +%s%N)
	t=$(ms "$t0" "$t1")
	if [ -z "$best" ] || [ "$t" -lt "$best" ]; then best=$t; loop=$(sed -n 's/.*t = 1 s, \([0-9.]*\)x real time.*/\1/p' "$d/v.txt"); fi
done
cpu=
if [ -x /usr/bin/time ]; then
	/usr/bin/time -f '%U %S' -o "$d/cpu.txt" "$B/simulate" -f "$d/in.tsv" > /dev/null 2>&1 &&
		cpu=$(awk '{ printf "%.0f", 1000 * ($1 + $2) }' "$d/cpu.txt")
fi
verdict=ok; [ "$best" -lt 50 ] || verdict=SLOW
printf 'simulate -f over 1 s, whole process: best of 5 %d ms wall (target < 50 ms: %s)%s; loop alone %sx real time (%s ms); cold start (building the path cache) %d ms; load %s\n' \
	"$best" "$verdict" "${cpu:+, $cpu ms CPU}" "$loop" "$(awk -v f="$loop" 'BEGIN { if (f > 0) printf "%.1f", 1000 / f; else print "?" }')" \
	"$cold" "$(cut -d' ' -f1-3 /proc/loadavg)"
