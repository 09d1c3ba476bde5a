# SPDX-License-Identifier: BSD-2-Clause
# simulate -E: damaged msk_torque_t messages (written here byte by byte) end
# the run with a message naming the channel, the message, the field and its
# byte, exit 1 and no output file (lcm-gen's decoder trusted the lengths: a
# string length of -1 was a wild memcpy, a count of 2^31-1 a huge malloc).
. "$TESTDIR/../lib.sh"
. "$TESTDIR/../lcmlog.sh"
[ -n "${MSK_UNIT:-}" ] && [ -x "$MSK_UNIT/test_exo" ] || skip "no test_exo (MSK_UNIT) to publish an msk_torque_t"
C=MSK_TORQUE
"$MSK_UNIT/test_exo" log "$PWD/fp.lcm" || die "writing a torque log"
FP=$(fingerprint fp.lcm)
[ "$(echo $FP | wc -w)" -eq 8 ] || die "no fingerprint in fp.lcm"
# bytes: fingerprint 0, utime 8, t 16, n 24, coord[0] 28 (length) 32..44, tau[0] 45..52
msg() { oct $FP; be64 0; dbl "$1"; be32 1; str knee_angle_r; dbl 0x4028000000000000; }   # tau 12 N m
msg 0 > m1
printf '# time[s]\tpsoas_r.excitation\n0\t0\n1\t0\n' > zero.tsv
T1=0x3F50624DD2F1A9FC   # 0.001 s
run() { { event 0 $C m1; event 1 $C "$1"; } > "$1.lcm"; expect_fail 1 "$2" simulate -z -t 0.01 -o out.tsv -E "file://$PWD/$1.lcm?speed=0" zero.tsv
	[ ! -e out.tsv ] && ! ls out.tsv.tmp* > /dev/null 2>&1 || die "$1: output left behind"; }
{ oct $FP; be64 0; dbl $T1; be32 1; be32 -1; printf 'knee_angle_r'; oct 0; dbl 0; } > neg
run neg "LCM $C message 2: msk_torque_t coord\[0\] at byte 28: string length -1 is not positive"
{ oct $FP; be64 0; dbl $T1; be32 1; be32 13; printf 'knee_angle_rx'; dbl 0; } > nonul
run nonul "LCM $C message 2: msk_torque_t coord\[0\] at byte 28: string of length 13 has no NUL at its end"
{ oct $FP; be64 0; dbl $T1; be32 0x7fffffff; str knee_angle_r; dbl 0; } > huge
run huge "LCM $C message 2: msk_torque_t n at byte 24: count 2147483647 exceeds the limit of [0-9]"
{ oct $FP; be64 0; dbl $T1; be32 -3; } > negn
run negn "LCM $C message 2: msk_torque_t n at byte 24: count -3 is negative"
msg $T1 | head -c 50 > cut
run cut "LCM $C message 2: msk_torque_t tau\[0\] at byte 45: the message ends after 5 of the field's 8 bytes (the message has 50 bytes)"
{ msg $T1; oct 0; } > long
run long "LCM $C message 2: msk_torque_t: 1 bytes after its last field at byte 53"
{ oct 1; msg $T1 | tail -c +2; } > fpx
run fpx "LCM $C message 2: not an msk_torque_t message: fingerprint 0x01"
# the message right, its content not: an unknown coordinate
{ oct $FP; be64 0; dbl $T1; be32 1; str no_such_coord; dbl 0; } > unk
run unk "no coordinate 'no_such_coord' in model"
# the valid pair: two commands of 12 N m at 0 and 1 ms; a step of 1 ms and -t 0.001 uses both
{ event 0 $C m1; msg $T1 > m2; event 1 $C m2; } > ok.lcm
simulate -z -k 0.001 -t 0.001 -d 0.001 -s knee_angle_r.torque -E "file://$PWD/ok.lcm?speed=0" zero.tsv > ok.tsv 2> err.txt || die "the valid log: $(cat err.txt)"
near "$(col ok.tsv knee_angle_r.torque | tail -1)" 12 1e-12 "the valid hand-written torque log: 12 N m applied"
exit 0
