# SPDX-License-Identifier: BSD-2-Clause
# -X (joints whose sign is flipped) naming a joint that is not compared (-j):
# refused with a usage message (exit 2), not ignored.
. "$TESTDIR/../lib.sh"
awk 'BEGIN { print "# cycle[%]\thip_flexion_r[deg]\tknee_angle_r[deg]\tankle_angle_r[deg]"
	for (k = 0; k <= 100; k++) printf "%d\t%d\t%d\t%d\n", k, k, 2 * k, 3 }' > s.tsv
expect_fail 2 "-X knee_angel_r: 'knee_angel_r' is not one of the compared joints" gaitfit -X knee_angel_r s.tsv
expect_fail 2 "'no_joint' is not one of the compared joints" gaitfit -j hip_flexion_r -X hip_flexion_r,no_joint s.tsv
# a valid -X flips that joint's curve: the band mean of knee_angle_r at 50 % is -100
gaitfit -X knee_angle_r s.tsv > band.tsv || die "-X knee_angle_r"
near "$(col band.tsv knee_angle_r | sed -n 51p)" -100 1e-9 "-X knee_angle_r: mean at 50 % = -(2 x 50)"
exit 0
