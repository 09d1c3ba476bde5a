# SPDX-License-Identifier: BSD-2-Clause
# imu2angles -n: heel strikes from the shank's sagittal angular velocity and
# 101 rows per cycle.  World = ground (-w y); the shank sensor turns about z
# by 20 sin(2 pi (t - 1)) deg after a still second: its angular velocity
# crosses zero downwards at t = 1.25 + k s, the strikes; the thigh by
# 30 sin(2 pi (t - 1)) deg, so hip_flexion = -30 deg at 50 % of each cycle.
. "$TESTDIR/../lib.sh"
awk 'BEGIN { OFS = "\t"; pi = 3.14159265358979
	print "# time[s]\tpelvis.qw\tpelvis.qx\tpelvis.qy\tpelvis.qz\tthigh.qw\tthigh.qx\tthigh.qy\tthigh.qz\tshank.qw\tshank.qx\tshank.qy\tshank.qz"
	for (k = 0; k <= 500; k++) { t = k / 100; s = t < 1 ? 0 : sin(2 * pi * (t - 1))
		a = 30 * s * pi / 360; b = 20 * s * pi / 360
		printf "%.2f\t1\t0\t0\t0\t%.15f\t0\t0\t%.15f\t%.15f\t0\t0\t%.15f\n", t, cos(a), sin(a), cos(b), sin(b) } }' > q.tsv
imu2angles -w y -n q.tsv > c.tsv 2> err.txt || die "imu2angles -n failed: $(cat err.txt)"
grep -q '^# cycle	gait_cycle\[%\]	time\[s\]	hip_flexion_r\[deg\]' c.tsv || die "header: $(grep '^# ' c.tsv)"
pass "header: cycle, gait_cycle[%], time[s], angles"
[ "$(grep -vc '^#' c.tsv)" -eq 303 ] || die "rows: $(grep -vc '^#' c.tsv), want 3 x 101"
pass "3 cycles x 101 rows"
near "$(col c.tsv time | sed -n 1p)" 1.25 0.002 "first strike [s]"
near "$(col c.tsv time | sed -n 102p)" 2.25 0.002 "second strike [s]"
near "$(col c.tsv time | sed -n 303p)" 4.25 0.002 "last strike [s]"
near "$(awk -F'\t' '!/^#/ && $1 == 2 && $2 == 50 { print $4 }' c.tsv)" -30 0.05 "cycle 2 at 50 %: hip_flexion_r [deg]"
