# SPDX-License-Identifier: BSD-2-Clause
# simulate: bad input and bad usage, each with its exit status and message.
. "$TESTDIR/../lib.sh"
printf '# time[s]\tpsoas_r.excitation\n0\t1\n0.02\t1\n' > ok.tsv
expect_fail 1 "missing column '.*\.excitation' (87 muscles missing; -z" simulate < ok.tsv
printf '# time[s]\tpsoas_r.excitation\tfoo_r.excitation\n0\t1\t0\n' > unk.tsv
expect_fail 1 "<stdin>:0*:*3*.*column 'foo_r.excitation': no muscle 'foo_r'" simulate -z < unk.tsv
printf '# time[s]\tpsoas_r.activation\n0\t1\n' > notexc.tsv
expect_fail 1 "column 'psoas_r.activation': not '<muscle>.excitation'" simulate -z < notexc.tsv
printf '# time[s]\tpsoas_r.excitation\n0\t1\n0.01\t1.5\n' > range.tsv
expect_fail 1 "<stdin>:3:2: column 'psoas_r.excitation': excitation 1.5 outside \[0, 1\]" simulate -z < range.tsv
printf '# time[s]\tpsoas_r.excitation\n0\t1\n0.01\t-0.1\n' > neg.tsv
expect_fail 1 "<stdin>:3:2: .*outside" simulate -z < neg.tsv
printf '# time[s]\tpsoas_r.excitation\n0\t1\n0.02\t1\n0.01\t1\n' > mono.tsv
expect_fail 1 "<stdin>:4:1: column 'time': time 0.01 does not increase" simulate -z < mono.tsv
printf '# time[s]\tpsoas_r.excitation\n0\t1\n0.01\tNaN\n' > nan.tsv
expect_fail 1 "<stdin>:3:2: column 'psoas_r.excitation': NaN" simulate -z < nan.tsv
# truncated stream: the rows before the cut are written and form a valid table
printf '# time[s]\tpsoas_r.excitation\n0\t1\n0.05\t1\n0.1' > trunc.tsv
expect_fail 1 "truncated" simulate -z -s time < trunc.tsv
[ "$(grep -vc '^#' out.txt)" -ge 1 ] && grep -q '^# time\[s\]$' out.txt || die "truncated run: output is not a table: $(cat out.txt)"
awk -F'\t' '!/^#/ && NF != 1 { exit 1 }' out.txt || die "half row written"
pass "truncated input: what was written is a valid table ($(grep -vc '^#' out.txt) rows)"
expect_fail 1 "input ends at t = 0.02 s, before -t 1" simulate -z -t 1 < ok.tsv
printf '# time[s]\tpsoas_r.excitation\n' > empty.tsv
expect_fail 1 "no data rows" simulate -z < empty.tsv
printf '# psoas_r.excitation\n1\n' > notime.tsv
expect_fail 1 "missing column 'time'" simulate -z < notime.tsv
expect_fail 1 "nofile.tsv" simulate -z nofile.tsv
expect_fail 2 "not a multiple of the step" simulate -z -d 0.0015 < ok.tsv
expect_fail 2 "step must be in" simulate -z -k 0 < ok.tsv
expect_fail 2 "usage:" simulate -Q
expect_fail 1 "outside the coordinate's range" simulate -z -p knee_angle_r=150 < ok.tsv
expect_fail 1 "unknown coordinate 'kne'" simulate -z -p kne=10 < ok.tsv
expect_fail 1 "patellofemoral_r_tx is not a free coordinate" simulate -z -p patellofemoral_r_tx=0.01 < ok.tsv
expect_fail 1 "write error" sh -c 'simulate -z -s time < ok.tsv > /dev/full'
expect_fail 1 "" simulate -z -m nosuchmodel < ok.tsv
# -o to a missing folder fails without leaving files
expect_fail 1 "nodir" simulate -z -o nodir/x.tsv < ok.tsv


simulate -h > help.txt && grep -q "^usage: simulate" help.txt || die "-h"
pass "-h prints usage to stdout"
echo "1..$N_OK"
