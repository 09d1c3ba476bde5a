# SPDX-License-Identifier: BSD-2-Clause
# momentarm -A over coordinate ranges no sweep can cover (issue 13, item 4):
# +-1e308 rad exited 1 without a word, +-1e5 rad ran for minutes.
. "$TESTDIR/../lib.sh"
T="timeout 60"
D="$MSK_SHAREDIR/models/default.msk"
[ -r "$D" ] || die "no compiled default model $D"
# coord NAME TYPE DEF LO HI ...: the range is fields 5 and 6
awk '$1 == "coord" && $2 == "knee_angle_r" { $5 = "-1e308"; $6 = "1e308" } { print }' "$D" > huge.msk
awk '$1 == "coord" && $2 == "knee_angle_r" { $5 = "-1e5"; $6 = "1e5" } { print }' "$D" > wide.msk
cmp -s huge.msk "$D" && die "range edit did not apply"
expect_fail 1 "huge.msk:[0-9]*: coordinate knee_angle_r: range -1e+308 rad is not physically meaningful" $T momentarm -m ./huge.msk -A -M bflh_r
[ -s out.txt ] && die "-A wrote output before refusing the range"
pass "-A: nothing on stdout"
expect_fail 1 "-A: coordinate knee_angle_r: range -100000:100000 rad" $T momentarm -m ./wide.msk -A -M bflh_r
# -c over the same range stays under -r's cap too
expect_fail 2 "more than 10000000 grid points" $T momentarm -m ./wide.msk -j knee_angle_r -M bflh_r
