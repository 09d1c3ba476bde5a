# SPDX-License-Identifier: BSD-2-Clause
# The validation figures of make report (mk/validate.sh: Tables 8, 9, 10 and
# Fig. 15) against their golden values (share/data/validation_golden.tsv,
# earlier verified output with stated tolerances): a change that moves one
# beyond its tolerance fails here; the comparison itself fails on a moved or
# a missing figure.
. "$TESTDIR/../lib.sh"
MK=$TESTDIR/../../mk
sh "$MK/validate.sh" work > fig.tsv 2> err.txt || die "validate.sh: $(cat err.txt)"
[ "$(grep -c . fig.tsv)" -eq "$(grep -vc '^#' "$TESTDIR/../../share/data/validation_golden.tsv")" ] || die "figure count: $(grep -c . fig.tsv)"
sh "$MK/check-golden.sh" fig.tsv > cmp.txt || die "figures moved: $(grep -v '^ok' cmp.txt)"
pass "$(tail -1 cmp.txt)"
# the comparison can fail: one figure moved by twice its tolerance, one missing
awk -F'\t' -v OFS='\t' '$1 == "fig15.hip_flexion_r.peak" { $2 += 0.002 } { print }' fig.tsv > moved.tsv
sh "$MK/check-golden.sh" moved.tsv > m.txt && die "a moved figure passed"
grep -q '^MOVED fig15.hip_flexion_r.peak' m.txt || die "moved: $(cat m.txt)"
grep -v '^table10.normal.knee' fig.tsv > miss.tsv
sh "$MK/check-golden.sh" miss.tsv > n.txt && die "a missing figure passed"
grep -q '^MISSING table10.normal.knee_angle_r.rmse' n.txt || die "missing: $(cat n.txt)"
pass "a figure moved by 2x its tolerance, or missing, fails the comparison"
