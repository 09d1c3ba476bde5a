# SPDX-License-Identifier: BSD-2-Clause
# Bad input: exit codes and messages with file:line:col.
. "$TESTDIR/../lib.sh"
mk() { awk -v OFMT=%.15g -v n=$1 'BEGIN { print "# time[s]\thip_flexion_r[deg]\tknee_angle_r[deg]\tankle_angle_r[deg]"
	for (i = 0; i < n; i++) printf "%g\t%g\t%g\t%g\n", i / 100, i, 2 * i, 3 * i }'; }
mk 50 > a.tsv; mk 60 > b.tsv
expect_fail 1 "b.tsv has 60 rows, a.tsv 50 rows: tables of different lengths" gaitfit a.tsv b.tsv
expect_fail 1 "b.tsv has 60 rows, a.tsv 50 rows: tables of different lengths" gaitfit -f a.tsv a.tsv b.tsv
expect_fail 1 "reference a.tsv has 50 rows, b.tsv has 60: tables of different lengths" gaitfit -f a.tsv b.tsv
mk 50 > c.tsv
gaitfit -f a.tsv c.tsv > rep.tsv || die "row-by-row comparison of equal lengths"
near "$(awk -v OFMT=%.15g '$1 == "knee_angle_r" { print $2 }' rep.tsv)" 0 0 "row by row: identical"
# missing joint column
cut -f1,2,4 a.tsv > m.tsv
expect_fail 1 "m.tsv:1: missing column 'knee_angle_r'" gaitfit -f a.tsv m.tsv
# NaN in the data: file:line:col
awk -v OFMT=%.15g -F'\t' -v OFS='\t' 'NR == 8 { $3 = "NaN" } { print }' a.tsv > n.tsv
expect_fail 1 "n.tsv:8:3: column 'knee_angle_r\[deg\]': 'NaN': gaitfit needs complete curves" gaitfit -f a.tsv n.tsv
awk -v OFMT=%.15g -F'\t' -v OFS='\t' 'NR == 5 { $2 = "1.2.3" } { print }' a.tsv > x.tsv
expect_fail 1 "x.tsv:5:2: column 'hip_flexion_r\[deg\]': bad number '1.2.3'" gaitfit -f a.tsv x.tsv
# not an angle
sed '1s/knee_angle_r\[deg\]/knee_angle_r[m]/' a.tsv > u.tsv
expect_fail 1 "u.tsv:1:3: column 'knee_angle_r': unit 'm' is not one for a rotation" gaitfit -f a.tsv u.tsv
# heel strikes outside the record, too few, decreasing time
expect_fail 1 "heel strike 7 s is outside the record" gaitfit -f a.tsv -e 0.1,7 c.tsv
expect_fail 2 "need at least two heel strikes" gaitfit -f a.tsv -e 0.1 c.tsv
expect_fail 2 "heel strikes must increase" gaitfit -f a.tsv -e 0.3,0.1 c.tsv
awk -v OFMT=%.15g -F'\t' -v OFS='\t' 'NR == 10 { $1 = "0.01" } { print }' a.tsv > d.tsv
expect_fail 1 "d.tsv:10:1: column 'time' must increase" gaitfit -e 0.1,0.3 d.tsv
expect_fail 1 "missing column 'grf'" gaitfit -H grf c.tsv
expect_fail 1 "fewer than two heel strikes" gaitfit -H hip_flexion_r:1000 c.tsv
# % cycle against a time table
awk -v OFMT=%.15g 'BEGIN { print "# cycle[%]\thip_flexion_r[deg]\tknee_angle_r[deg]\tankle_angle_r[deg]"; for (k = 0; k <= 100; k++) print k "\t0\t0\t0" }' > cyc.tsv
expect_fail 1 "cyc.tsv is in % cycle but c.tsv is not normalised" gaitfit -f cyc.tsv c.tsv
awk -v OFMT=%.15g 'BEGIN { print "# cycle[%]\thip_flexion_r[deg]\tknee_angle_r[deg]\tankle_angle_r[deg]"; for (k = 0; k <= 50; k++) print k "\t0\t0\t0" }' > half.tsv
expect_fail 1 "column 'cycle' must cover 0..100" gaitfit -f cyc.tsv half.tsv
expect_fail 1 "a band needs cycles" gaitfit c.tsv
expect_fail 1 "nothere.tsv: cannot open" gaitfit -f a.tsv nothere.tsv
# no half-written output
expect_fail 1 "missing column" gaitfit -f a.tsv -o out.tsv m.tsv
[ ! -e out.tsv ] || die "output file left behind"; ls | grep -q 'out.tsv.tmp' && die "temporary file left behind"
pass "no output file after an error"
# usage
expect_fail 2 "usage: gaitfit" gaitfit -Z
expect_fail 2 "unknown NMSE kind 'foo'" gaitfit -N foo a.tsv
expect_fail 2 "-T: CASE is 'normal' or 'ms'" gaitfit -T sick a.tsv
expect_fail 2 "-F needs -o FILE" gaitfit -F -m default -f normal
gaitfit -h | grep -q "^usage: gaitfit" || die "-h"; pass "-h prints usage to stdout"
# write error
expect_fail 1 "write error" sh -c 'gaitfit -f cyc.tsv cyc.tsv > /dev/full'
# -T reads the paper's Table 10 from $MSK_SHAREDIR/data/paper_table10.tsv: a damaged copy
# is a data error with its place
mkdir -p sh/data
cp "$MSK_SHAREDIR/data/gait_normal.tsv" sh/data/
sed 's/^normal	KFE	knee_angle	2.793/normal	KFE	knee_angle	2.7x3/' "$MSK_SHAREDIR/data/paper_table10.tsv" > sh/data/paper_table10.tsv
expect_fail 1 "paper_table10.tsv:13:4: column 'rmse\[deg\]'" env MSK_SHAREDIR="$PWD/sh" gaitfit -T normal sh/data/gait_normal.tsv
grep -v '^normal' "$MSK_SHAREDIR/data/paper_table10.tsv" > sh/data/paper_table10.tsv
expect_fail 1 "no rows for case 'normal'" env MSK_SHAREDIR="$PWD/sh" gaitfit -T normal sh/data/gait_normal.tsv
