# SPDX-License-Identifier: BSD-2-Clause
# Fit mode: the excitation table reproduces the fit's simulation (-i round
# trip), the report agrees with report mode on the fitted angles, exit 1 and
# the best result written when the fit does not converge, bad input.
# (-n 0 and -n 3: a few simulations of one 1.234 s cycle, well under 20 s.)
. "$TESTDIR/../lib.sh"
R=$MSK_SHAREDIR/data/gait_normal.tsv
rmse() { awk -F'\t' -v j="$2" '$1 == j { print $2 }' "$1"; }
# start point only (static optimisation): exit 0, table of 101 rows x (time + 88 muscles)
gaitfit -F -f normal -n 0 -o exc.tsv -Q ang.tsv > rep.tsv 2> err.txt || die "fit -n 0: $(cat err.txt)"
[ "$(grep -vc '^#' exc.tsv)" -eq 101 ] || die "101 excitation rows"; pass "101 excitation rows"
[ "$(grep '^# ' exc.tsv | tr '\t' '\n' | grep -c '\.excitation$')" -eq 88 ] || die "88 excitation columns"; pass "88 muscle columns"
near "$(col exc.tsv time | tail -1)" 1.234 1e-9 "last row at the cycle time"
awk -F'\t' '!/^#/ { for (i = 2; i <= NF; i++) if ($i < 0 || $i > 1) bad = 1 } END { exit bad }' exc.tsv || die "excitations in [0, 1]"
pass "excitations in [0, 1]"
[ "$(col exc.tsv soleus_l.excitation | sort -u)" = 0 ] || die "left leg not excited"; pass "left-leg muscles 0"
grep -q 'pelvis fixed, converged)' rep.tsv && ! grep -q 'NOT converged' rep.tsv || die "report header: $(head -2 rep.tsv)"; pass "report says converged (not 'NOT converged')"
# the report of the fit = report mode on the fitted angles against the same reference
gaitfit -f normal ang.tsv > rep2.tsv || die "report mode on ang.tsv"
for j in hip_flexion_r knee_angle_r ankle_angle_r; do
	near "$(rmse rep.tsv $j)" "$(rmse rep2.tsv $j)" 1e-6 "$j: fit report = report mode on -c angles"
done
# the written table reproduces the simulation: -i exc.tsv -n 0 gives the same RMSEs
gaitfit -F -f normal -i exc.tsv -n 0 -o exc2.tsv > rep3.tsv 2> err.txt || die "-i round trip: $(cat err.txt)"
for j in hip_flexion_r knee_angle_r ankle_angle_r; do
	near "$(rmse rep3.tsv $j)" "$(rmse rep.tsv $j)" 1e-6 "$j: -i of the written table reproduces the fit"
done
cmp -s exc.tsv exc2.tsv && die "exc2 should have its own provenance"
grep -v '^#' exc.tsv > a.dat; grep -v '^#' exc2.tsv > b.dat
paste a.dat b.dat | awk -F'\t' '{ n = NF / 2; for (i = 1; i <= n; i++) { d = $i - $(i + n); if (d < 0) d = -d; if (d > 1e-9) bad = 1 } } END { exit bad }' ||
	die "-i: same excitations"
pass "-i -n 0 writes the same excitations (to the printed digits)"
# a cycle[%] excitation table is read as well (time = cycle/100 T)
awk -F'\t' -v OFS='\t' '/^##/ { next } /^#/ { sub(/time\[s\]/, "cycle[%]"); print; next } { $1 = 100 * $1 / 1.234; print }' exc.tsv > excc.tsv
gaitfit -F -f normal -i excc.tsv -n 0 -o exc3.tsv > rep4.tsv || die "-i cycle table"
near "$(rmse rep4.tsv knee_angle_r)" "$(rmse rep.tsv knee_angle_r)" 1e-6 "-i with cycle[%]"
# not converged: 3 simulations and nothing accepted -> exit 1, best result written
expect_fail 1 "did not converge (maximum evaluations reached after 3 evaluations" gaitfit -F -f normal -n 3 -G 0 -A 0 -o nc.tsv -Q nca.tsv
[ -s nc.tsv ] && [ "$(grep -vc '^#' nc.tsv)" -eq 101 ] || die "non-converged fit: table written"; pass "non-converged: table written"
grep -q 'NOT CONVERGED' nc.tsv || die "provenance says not converged"; pass "provenance line says NOT CONVERGED"
grep -q 'NOT converged' out.txt || die "report says not converged"; pass "report still printed"
b=$(sed -n 's/.*result: cost \([0-9.e+-]*\) deg^2 (start \([0-9.e+-]*\)).*/\1 \2/p' nc.tsv)
awk -v c="${b% *}" -v s="${b#* }" 'BEGIN { exit !(c <= s) }' || die "best <= start ($b)"; pass "best cost <= start cost ($b)"
# the global stage counts too: -n 2 with -G 5 -> still exit 1 after 2
expect_fail 1 "after 2 evaluations" gaitfit -F -f normal -n 2 -G 5 -A 0 -o nc2.tsv
# bad input
cut -f1-7,9- "$R" > noknee.tsv
expect_fail 1 "noknee.tsv:.*missing column 'knee_angle_r'" gaitfit -F -f noknee.tsv -o x.tsv
[ ! -e x.tsv ] || die "no table after a bad reference"; pass "no output after a bad reference"
expect_fail 1 "no coordinate 'hip_flexion' in model" sh -c "sed '/^# /s/\thip_flexion_r\[deg\]/\thip_flexion[deg]/' '$R' > hf.tsv && gaitfit -F -f hf.tsv -j hip_flexion,knee_angle_r -o x.tsv"
expect_fail 2 "-B: expected a number in (0, 1]" gaitfit -F -f normal -B 0 -o x.tsv
expect_fail 2 "-B: expected a number in (0, 1]" gaitfit -F -f normal -B 1.5 -o x.tsv
expect_fail 2 "-B: expected a number" gaitfit -F -f normal -B -0.2 -o x.tsv
expect_fail 2 "-K: expected an integer in \[1, 64\]" gaitfit -F -f normal -K 0 -o x.tsv
expect_fail 2 "-w: expected three weights" gaitfit -F -f normal -w 1,2 -o x.tsv
expect_fail 2 "-k: expected a number in (0, 0.1\]" gaitfit -F -f normal -k 0.5 -o x.tsv
expect_fail 2 "-F needs -o FILE" gaitfit -F -f normal
expect_fail 2 "-F needs a reference" gaitfit -F -o x.tsv
expect_fail 2 "-F takes no SIM operands" gaitfit -F -f normal -o x.tsv sim.tsv
expect_fail 2 "-K applies to the fit mode only" gaitfit -f normal -K 4 ang.tsv
expect_fail 1 "no muscle group or muscle 'hip-flexion_x'" gaitfit -F -f normal -g hip-flexion_x -o x.tsv
awk -F'\t' -v OFS='\t' 'NR == 12 { $3 = 1.5 } { print }' exc.tsv > bad.tsv
expect_fail 1 "bad.tsv:12:3: column 'addlong_r.excitation': excitation 1.5 outside \[0, 1\]" gaitfit -F -f normal -i bad.tsv -n 0 -o x.tsv
head -42 exc.tsv > short.tsv
expect_fail 1 "short.tsv: the excitations cover 0..0.4.* not the cycle 0..1.234 s" gaitfit -F -f normal -i short.tsv -n 0 -o x.tsv
[ ! -e x.tsv ] && ! ls | grep -q 'x.tsv.tmp' || die "half-written output left"; pass "no output or temporary file after errors"
# write errors
expect_fail 1 "write error" gaitfit -F -f normal -n 0 -o /dev/full
expect_fail 1 "write error" sh -c 'gaitfit -F -f normal -n 0 -o w.tsv > /dev/full'
