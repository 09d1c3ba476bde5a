# SPDX-License-Identifier: BSD-2-Clause
# examples/experiments/fes-sweep: the FES sweep Makefile at reduced size.
# make -j4 and make -j1 write byte-identical summaries, as does the GNU
# parallel recipe; a row equals the hand-run pipeline (all 88 muscles, no
# -S/-z); peak hip flexion rises with current and frequency, its time does
# not grow with current; an up-to-date tree does nothing; a changed input
# re-runs only what depends on it; a failing run leaves no summary and no
# temporary file.
. "$TESTDIR/../lib.sh"
MK="$TESTDIR/../../examples/experiments/fes-sweep"
run() { out=$1; shift; make -s -f "$MK/Makefile" BIN="$MSK_BIN" OUT="$out" "CURRENTS=25 35 50" "FREQS=15 40" DUR=0.8 "$@"; }
run j4 -j4 || die "make -j4"
run j1 -j1 || die "make -j1"
cmp j4/summary.tsv j1/summary.tsv || die "-j4 and -j1 summaries differ"; pass "make -j4 and -j1: byte-identical summaries"
rows=$(grep -vc '^#' j1/summary.tsv)
[ "$rows" -eq 6 ] || die "$rows rows, want 6"; pass "6 runs (3 currents x 2 frequencies)"
cut -f1,2 j1/summary.tsv | grep -v '^#' | tr '\t\n' ': ' > order
[ "$(cat order)" = "25:15 25:40 35:15 35:40 50:15 50:40 " ] || die "rows in the order $(cat order)"; pass "rows in the grid's order"
# one row against the pipeline by hand
fesgen -g hip-flexion -i 35 -f 40 -t 0.8 | simulate -s time,hip_flexion_r > hand.tsv || die "hand pipeline"
hp=$(awk -v col=hip_flexion_r -f "$MK/../peak.awk" hand.tsv)
row=$(awk -F'\t' '$1 == 35 && $2 == 40 { print $3 "\t" $4 }' j1/summary.tsv)
near "$(echo "$row" | cut -f1)" "$(echo "$hp" | cut -f1)" 1e-9 "35 mA 40 Hz peak = the hand pipeline's (all 88 muscles)"
near "$(echo "$row" | cut -f2)" "$(echo "$hp" | cut -f2)" 0 "35 mA 40 Hz time to peak = the hand pipeline's"
# trends: more charge, more recruitment (current), more fused force (frequency)
awk -F'\t' '!/^#/ { p[$1, $2] = $3; t[$1, $2] = $4 }
	END { split("25 35 50", c, " "); split("15 40", f, " ")
	  for (i = 1; i <= 3; i++) if (!(p[c[i], 15] < p[c[i], 40])) { print "frequency at " c[i] " mA"; exit 1 }
	  for (j = 1; j <= 2; j++) for (i = 1; i < 3; i++) {
	    if (!(p[c[i], f[j]] < p[c[i + 1], f[j]])) { print "current at " f[j] " Hz"; exit 1 }
	    if (!(t[c[i], f[j]] >= t[c[i + 1], f[j]])) { print "time to peak at " f[j] " Hz"; exit 1 } }
	  if (!(p[50, 40] > 5 * p[25, 15])) { print "range"; exit 1 } }' j1/summary.tsv > trend.txt ||
	die "not monotone: $(cat trend.txt)"
pass "peak rises with current and with frequency, time to peak does not grow with current"
# make's bookkeeping: up to date, then one input changed
run j1 -q || die "a second make would run again"; pass "an up-to-date sweep: make -q says so"
sleep 1; touch j1/fes_35mA_40Hz.tsv
run j1 -n > plan.txt
grep -q 'run_35mA_40Hz' plan.txt && grep -q 'summary.tsv' plan.txt || die "the changed run is not redone: $(cat plan.txt)"
[ "$(grep -c -- '-o j1/run_' plan.txt)" -eq 1 ] || die "more than the changed run re-simulated: $(cat plan.txt)"
pass "a changed excitation re-runs its simulation and the summary only"
# GNU parallel: the same targets, the same bytes
if command -v parallel > /dev/null 2>&1; then
	sh "$MK/parallel.sh" -j 3 BIN="$MSK_BIN" OUT=par "CURRENTS=25 35 50" "FREQS=15 40" DUR=0.8 || die "parallel.sh"
	cmp par/summary.tsv j1/summary.tsv || die "GNU parallel's summary differs"; pass "GNU parallel -j 3: byte-identical summary"
else
	echo "# GNU parallel not installed: parallel.sh not run"
fi
# a bad run: make fails, no summary, no temporary files
run bad "CURRENTS=35 x" -j2 > bad.out 2>&1 && die "a sweep with current 'x' succeeded"
grep -q "fesgen: -i" bad.out || die "no fesgen message for -i x: $(cat bad.out)"
[ ! -e bad/summary.tsv ] || die "a summary after a failed run"
[ -z "$(ls bad | grep -e tmp -e '_xmA_')" ] || die "left behind: $(ls bad)"
pass "current 'x': make fails with fesgen's message, no summary, nothing half-written"
