# SPDX-License-Identifier: BSD-2-Clause
# Range messages print the value with all the digits that matter (through
# msk_num, as msk_fmt_num prints numbers): 1.0000001 is not "1" (before:
# "excitation 1 outside [0, 1]", a message that contradicts itself).
. "$TESTDIR/../lib.sh"
printf '# time[s]\tbflh_r.excitation\n0\t0.5\n0.01\t1.0000001\n' > e.tsv
expect_fail 1 "e.tsv:3:2: column 'bflh_r.excitation': excitation 1.0000001 outside \[0, 1\]" simulate -z e.tsv
expect_fail 2 "-A: 1.0000001 outside \[0, 1\]" fesgen -g bflh_r -A 1.0000001 -t 0.1
