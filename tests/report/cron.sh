# SPDX-License-Identifier: BSD-2-Clause
# mk/report.sh as cron runs it (quick mode: the summary and the validation
# figures): a dated folder with an HTML index, the figures within their
# golden bounds (exit 0), the second run compared with the first, a figure
# beyond its bound -> exit 1 and the log says so, an overlapping run -> exit 3
# at once (flock).
. "$TESTDIR/../lib.sh"
command -v flock > /dev/null || skip "no flock"
ROOT=$(cd "$TESTDIR/../.." && pwd)
ln -s "$ROOT/mk" mk; ln -s "$ROOT/share" share
export MSK_REPORT_QUICK=1
sh mk/report.sh > out1.txt 2> err1.txt || die "report: exit $?: $(tail -5 out1.txt) $(cat err1.txt)"
run1=$(readlink report/latest)
[ -f "report/$run1/index.html" ] && [ -f "report/$run1/figures.tsv" ] || die "no dated folder with index.html: $(ls -R report | head)"
case "$run1" in runs/20[0-9][0-9]-[01][0-9]-[0-3][0-9]T[0-9]*Z) ;; *) die "folder name $run1" ;; esac
grep -q 'Validation figures: <b>ok</b>' "report/$run1/index.html" || die "index: $(head -5 "report/$run1/index.html")"
pass "a dated folder ($run1) with an HTML index; figures within their bounds"
grep -q "end ${run1#runs/}: figures ok, exit 0" report/report.log || die "log: $(cat report/report.log)"
pass "the log has the run"
sleep 1
sh mk/report.sh > out2.txt 2>&1 || die "second run: $(tail -5 out2.txt)"
grep -q "against the previous run (${run1#runs/})" out2.txt && grep -q '29 figures unchanged' out2.txt || die "previous: $(grep -A3 previous out2.txt)"
pass "the second run is compared with the first: unchanged"
awk -F'\t' -v OFS='\t' '$1 == "table9.knee-flexion.peak" { $2 += 1 } { print }' share/data/validation_golden.tsv > gold.tsv
sleep 1
MSK_GOLDEN=$PWD/gold.tsv sh mk/report.sh > out3.txt 2>&1 && die "a crossed bound exited 0"
grep -q '^  MOVED table9.knee-flexion.peak' out3.txt || die "crossed: $(grep -i moved out3.txt)"
tail -1 report/report.log | grep -q 'figures crossed, exit 1' || die "log: $(tail -1 report/report.log)"
pass "a figure beyond its bound: exit 1, reported and logged"
flock report/.lock sleep 20 & f=$!
sleep 1
sh mk/report.sh > out4.txt 2> err4.txt; rc=$?
kill -0 $f 2> /dev/null; held=$?       # the holder still runs: the report did not wait for it
kill $f 2> /dev/null; wait $f 2> /dev/null
[ "$rc" -eq 3 ] && grep -q 'another report is running' err4.txt || die "overlap: exit $rc, $(cat err4.txt)"
[ "$held" -eq 0 ] || die "the overlapping run waited for the lock"
pass "an overlapping run exits 3 at once"
