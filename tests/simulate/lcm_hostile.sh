# SPDX-License-Identifier: BSD-2-Clause
# simulate -l: damaged msk_excitation_t messages (written here byte by byte)
# end the run with a message naming the channel, the message, the field and
# its byte, exit 1 and no output file; a damaged log too; an input URL with
# mode= is refused before it can empty the log.
. "$TESTDIR/../lib.sh"
. "$TESTDIR/../lcmlog.sh"
C=MSK_EXCITATION
# the fingerprint of msk_excitation_t, from a message fesgen publishes
fesgen -g hip-flexion -t 0.001 -L "file://$PWD/fp.lcm?mode=w" || die "fesgen -L"
FP=$(fingerprint fp.lcm)
[ "$(echo $FP | wc -w)" -eq 8 ] || die "no fingerprint in fp.lcm"
# msg T_BITS U_BITS: one muscle, bflh_r (t and u as IEEE bits); bytes: fingerprint 0,
# utime 8, t 16, n 24, name[0] 28 (length) 32..38, u[0] 39..46
msg() { oct $FP; be64 0; dbl "$1"; be32 1; str bflh_r; dbl "$2"; }
msg 0 0x3FE0000000000000 > m1                      # t 0, u 0.5
msg 0x3F50624DD2F1A9FC 0x3FD0000000000000 > m2     # t 0.001 s, u 0.25
msg 0x3F60624DD2F1A9FC 0x3FF0000000000000 > m3     # t 0.002 s, u 1
log() { { event 0 $C m1; event 1 $C m2; event 2 $C "$1"; } > "$2"; }
log m3 ok.lcm
# the valid log: rows at 0, 1 and 2 ms with the excitations of messages 1-3
# (the step to 3 ms needs a 4th message: the end of the log ends the run)
simulate -z -d 0.001 -s time,bflh_r.excitation -l "file://$PWD/ok.lcm" > ok.tsv 2> err.txt || die "the valid log: $(cat err.txt)"
[ "$(col ok.tsv bflh_r.excitation | tr '\n' ' ')" = "0.5 0.25 1 " ] || die "the valid log: excitations $(col ok.tsv bflh_r.excitation | tr '\n' ' '), want 0.5 0.25 1"
pass "the valid hand-written log: 3 rows, bflh_r.excitation 0.5 0.25 1 from messages 1-3"

# message 3 damaged, field by field
{ oct $FP; be64 0; dbl 0x3F60624DD2F1A9FC; be32 1; be32 -1; printf 'bflh_r'; oct 0; dbl 0; } > neg
log neg neg.lcm
expect_fail 1 "LCM $C:3: msk_excitation_t name\[0\] at byte 28: string length -1 is not positive" simulate -z -l "file://$PWD/neg.lcm"
[ "$(wc -l < err.txt)" -eq 1 ] || die "one line on stderr, not $(wc -l < err.txt): $(cat err.txt)"
{ oct $FP; be64 0; dbl 0x3F60624DD2F1A9FC; be32 1; be32 7; printf 'bflh_rx'; dbl 0; } > nonul
log nonul nonul.lcm
expect_fail 1 "LCM $C:3: msk_excitation_t name\[0\] at byte 28: string of length 7 has no NUL at its end" simulate -z -l "file://$PWD/nonul.lcm"
{ oct $FP; be64 0; dbl 0x3F60624DD2F1A9FC; be32 0x7fffffff; str bflh_r; dbl 0; } > huge
log huge huge.lcm
expect_fail 1 "LCM $C:3: msk_excitation_t n at byte 24: count 2147483647 exceeds the limit of [0-9]" simulate -z -l "file://$PWD/huge.lcm"
{ oct $FP; be64 0; dbl 0x3F60624DD2F1A9FC; be32 -3; } > negn
log negn negn.lcm
expect_fail 1 "LCM $C:3: msk_excitation_t n at byte 24: count -3 is negative" simulate -z -l "file://$PWD/negn.lcm"
head -c 44 m3 > cut
log cut cut.lcm
expect_fail 1 "LCM $C:3: msk_excitation_t u\[0\] at byte 39: the message ends after 5 of the field's 8 bytes (the message has 44 bytes)" simulate -z -l "file://$PWD/cut.lcm"
{ cat m3; oct 0; } > long
log long long.lcm
expect_fail 1 "LCM $C:3: msk_excitation_t: 1 bytes after its last field at byte 47" simulate -z -l "file://$PWD/long.lcm"
{ oct 1; tail -c +2 m3; } > fpx
log fpx fpx.lcm
expect_fail 1 "LCM $C:3: not an msk_excitation_t message: fingerprint 0x01.*, not 0x.* (another message type, or damaged)" simulate -z -l "file://$PWD/fpx.lcm"
# the message right, its content not: an unknown muscle
{ oct $FP; be64 0; dbl 0x3F60624DD2F1A9FC; be32 1; str no_such_muscle; dbl 0; } > unk
log unk unk.lcm
expect_fail 1 "LCM $C:3: no muscle 'no_such_muscle' in model" simulate -z -l "file://$PWD/unk.lcm"
# -o: nothing written when the input breaks
expect_fail 1 "LCM $C:3: msk_excitation_t name\[0\] at byte 28" simulate -z -o out.tsv -l "file://$PWD/neg.lcm"
[ ! -e out.tsv ] && ! ls out.tsv.tmp* > /dev/null 2>&1 || die "-o: output left behind after a damaged message"
pass "-o: no output file after a damaged message"

# the log itself damaged: event 3's channel length -1 (LCM's reader would skip to the next sync word)
{ event 0 $C m1; event 1 $C m2; be32 0xEDA1DA01; be64 2; be64 2000; be32 -1; be32 47; printf '%s' $C; cat m3; } > badev.lcm
expect_fail 1 "badev.lcm: damaged LCM log: event 3 at byte 178: channel length (1 to 999) -1" simulate -z -l "file://$PWD/badev.lcm"
{ event 0 $C m1; event 1 $C m2; head -c 40 ok.lcm; } > trunc.lcm
expect_fail 1 "trunc.lcm: truncated LCM log: the 40 bytes after event 2 are not a complete event" simulate -z -l "file://$PWD/trunc.lcm"
{ event 0 OTHER m1; } > other.lcm
expect_fail 1 "other.lcm: no event on channel $C (1 events on other channels; -c CHAN)" simulate -z -l "file://$PWD/other.lcm"

# an input log takes no mode= (mode=w would empty it)
cp ok.lcm keep.lcm
expect_fail 2 "an input log takes no mode= (mode=w would overwrite it)" simulate -z -l "file://$PWD/ok.lcm?mode=w"
cmp -s ok.lcm keep.lcm || die "-l ...?mode=w changed the log"
pass "the log is intact after the refused mode=w"
exit 0
