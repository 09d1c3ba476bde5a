#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# run.sh check|fuzz FUZZ_BUILD SECONDS -- run every harness FUZZ_BUILD/fuzz/fuzz_*
# (built by `make fuzz-bins`), one after another on one core:
#   check: replay each seed file once (a harness that crashes on its own seeds
#          fails), then fuzz SECONDS from the seeds in a scratch corpus;
#   fuzz:  fuzz SECONDS, keeping the corpus grown in FUZZ_BUILD/corpus/<name>
#          between runs; statistics at the end (-print_final_stats=1).
# Seeds are made afresh by tests/fuzz/seed_<name>.sh.  Crashes are saved as
# FUZZ_BUILD/artifacts/<name>-crash-*; exit status 1 when any harness failed.
set -u
mode=$1 B=$2 T=$3
cd "$(dirname "$0")/../.." || exit 1
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
mkdir -p "$B/artifacts" "$B/seed" "$B/corpus"
bad=0; n=0
for h in "$B"/fuzz/fuzz_*; do
	[ -x "$h" ] || continue
	name=${h##*/fuzz_}
	seed=$B/seed/$name
	rm -rf "$seed"; mkdir -p "$seed"
	if [ -f "tests/fuzz/seed_$name.sh" ]; then
		sh "tests/fuzz/seed_$name.sh" "$seed" || { echo "FAIL fuzz/$name: seed_$name.sh failed"; bad=1; continue; }
	fi
	[ -n "$(ls "$seed")" ] || printf 'x' > "$seed/empty"
	n=$((n + 1))
	log=$B/$name.$mode.log
	if [ "$mode" = check ]; then
		# every seed once, as individual inputs
		if ! "$h" -timeout=60 "$seed"/* > "$log" 2>&1; then
			echo "FAIL fuzz/$name: a seed input fails"; tail -30 "$log"; bad=1; continue
		fi
		work=$(mktemp -d "${TMPDIR:-/tmp}/msk-fuzz.XXXXXX")
	else
		work=$B/corpus/$name; mkdir -p "$work"
	fi
	if "$h" -max_total_time="$T" -timeout=25 -rss_limit_mb=2560 -print_final_stats=1 \
		-artifact_prefix="$B/artifacts/$name-" "$work" "$seed" >> "$log" 2>&1; then
		st=$(grep -E '^stat::(number_of_executed_units|peak_rss_mb)' "$log" | tail -2 | awk '{ printf "%s %s  ", $1, $2 }')
		cov=$(grep -E '^#[0-9]+.*(DONE|INITED).*cov:' "$log" | tail -1 | grep -oE 'cov: [0-9]+ ft: [0-9]+ corp: [0-9/]+[a-zA-Z]*')
		echo "PASS fuzz/$name ($mode, ${T} s): $cov  $st"
	else
		echo "FAIL fuzz/$name: see $log and $B/artifacts/$name-*"; grep -E 'ERROR|SUMMARY|runtime error|==[0-9]+==' "$log" | head -20; bad=1
	fi
	[ "$mode" = check ] && rm -rf "$work"
done
[ "$n" -gt 0 ] || { echo "fuzz: no harness under $B/fuzz"; exit 1; }
exit "$bad"
