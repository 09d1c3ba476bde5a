# SPDX-License-Identifier: BSD-2-Clause
# imu2angles -l: damaged msk_imu_t messages (written here byte by byte) end
# the run with a message naming the channel, the message, the field and its
# byte, exit 1 and no output file; a damaged log too.
. "$TESTDIR/../lib.sh"
. "$TESTDIR/../lcmlog.sh"
C=MSK_IMU
# the fingerprint of msk_imu_t, from a message -P publishes
printf '# time[s]\tpelvis.qw\tpelvis.qx\tpelvis.qy\tpelvis.qz\tthigh.qw\tthigh.qx\tthigh.qy\tthigh.qz\n0\t1\t0\t0\t0\t1\t0\t0\t0\n0.01\t1\t0\t0\t0\t1\t0\t0\t0\n' > fp.tsv
imu2angles -P "file://$PWD/fp.lcm?mode=w" fp.tsv > /dev/null 2> err.txt || die "imu2angles -P: $(cat err.txt)"
FP=$(fingerprint fp.lcm)
[ "$(echo $FP | wc -w)" -eq 8 ] || die "no fingerprint in fp.lcm"
ONE=0x3FF0000000000000 NAN=0x7FF8000000000000
# msg T_BITS: sensors pelvis and thigh, both at the identity, no raw data; bytes:
# fingerprint 0, utime 8, t 16, n 24, name[0] 28 (length) 32..38, name[1] 39 (length)
# 43..48, q[0] 49..80, q[1] 81..112, gyro 113, accel 161, mag 209..256
head_() { oct $FP; be64 0; dbl "$1"; }
rest() { for s in 0 1; do dbl $ONE; dbl 0; dbl 0; dbl 0; done; for k in 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18; do dbl $NAN; done; }
msg() { head_ "$1"; be32 2; str pelvis; str thigh; rest; }
msg 0 > m1
msg 0x3F847AE147AE147B > m2      # t 0.01 s
msg 0x3F947AE147AE147B > m3      # t 0.02 s
[ "$(wc -c < m3)" -eq 257 ] || die "m3: $(wc -c < m3) bytes, want 257"
log() { { event 0 $C m1; event 1 $C m2; event 2 $C "$1"; } > "$2"; }
log m3 ok.lcm
imu2angles -w y -l "file://$PWD/ok.lcm" > ok.tsv 2> err.txt || die "the valid log: $(cat err.txt)"
[ "$(grep -vc '^#' ok.tsv)" -eq 3 ] || die "the valid log: $(grep -vc '^#' ok.tsv) rows, want 3"
near "$(col ok.tsv hip_flexion_r | tail -1)" 0 1e-9 "the valid hand-written log: 3 rows, hip flexion 0 deg (both sensors at the identity)"

T3=0x3F947AE147AE147B
{ head_ $T3; be32 2; be32 -1; printf pelvis; oct 0; str thigh; rest; } > neg
log neg neg.lcm
expect_fail 1 "LCM $C:3: msk_imu_t name\[0\] at byte 28: string length -1 is not positive" imu2angles -w y -l "file://$PWD/neg.lcm"
[ "$(wc -l < err.txt)" -eq 1 ] || die "one line on stderr, not $(wc -l < err.txt): $(cat err.txt)"
{ head_ $T3; be32 2; be32 0x7fffffff; printf pelvis; oct 0; str thigh; rest; } > big
log big big.lcm
expect_fail 1 "LCM $C:3: msk_imu_t name\[0\] at byte 28: string length 2147483647 exceeds the 225 bytes left of the message (257 bytes)" imu2angles -w y -l "file://$PWD/big.lcm"
{ head_ $T3; be32 2; str pelvis; be32 6; printf thighx; rest; } > nonul
log nonul nonul.lcm
expect_fail 1 "LCM $C:3: msk_imu_t name\[1\] at byte 39: string of length 6 has no NUL at its end" imu2angles -w y -l "file://$PWD/nonul.lcm"
{ head_ $T3; be32 0x7fffffff; str pelvis; str thigh; rest; } > huge
log huge huge.lcm
expect_fail 1 "LCM $C:3: msk_imu_t n at byte 24: count 2147483647 exceeds the limit of 16" imu2angles -w y -l "file://$PWD/huge.lcm"
{ head_ $T3; be32 3; str pelvis; str thigh; rest; } > three
log three three.lcm
expect_fail 1 "LCM $C:3: msk_imu_t n at byte 24: count 3 needs at least 327 bytes; 229 are left of the message (257 bytes)" imu2angles -w y -l "file://$PWD/three.lcm"
head -c 256 m3 > cut
log cut cut.lcm
expect_fail 1 "LCM $C:3: msk_imu_t mag\[1\]\[2\] at byte 249: the message ends after 7 of the field's 8 bytes (the message has 256 bytes)" imu2angles -w y -l "file://$PWD/cut.lcm"
head -c 60 m3 > cut2
log cut2 cut2.lcm
expect_fail 1 "LCM $C:3: msk_imu_t n at byte 24: count 2 needs at least 218 bytes; 32 are left of the message (60 bytes)" imu2angles -w y -l "file://$PWD/cut2.lcm"
{ oct 0; tail -c +2 m3; } > fpx
log fpx fpx.lcm
expect_fail 1 "LCM $C:3: not an msk_imu_t message: fingerprint 0x00" imu2angles -w y -l "file://$PWD/fpx.lcm"
expect_fail 1 "LCM $C:3: msk_imu_t name\[0\] at byte 28" imu2angles -w y -o out.tsv -l "file://$PWD/neg.lcm"
[ ! -e out.tsv ] && ! ls out.tsv.tmp* > /dev/null 2>&1 || die "-o: output left behind after a damaged message"
pass "-o: no output file after a damaged message"
# the log damaged: event 2's data length negative (LCM's reader would skip to the next sync word)
{ event 0 $C m1; be32 0xEDA1DA01; be64 1; be64 1000; be32 ${#C}; be32 -257; printf '%s' $C; cat m2; event 2 $C m3; } > badev.lcm
expect_fail 1 "badev.lcm: damaged LCM log: event 2 at byte 292: negative data length -257" imu2angles -w y -l "file://$PWD/badev.lcm"
exit 0
