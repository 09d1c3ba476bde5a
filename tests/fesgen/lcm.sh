# SPDX-License-Identifier: BSD-2-Clause
# -L publishes msk_excitation_t on LCM instead of stdout (file:// log; the unit
# test test_fes reads such a log back with the LCM C API and checks the fields).
. "$TESTDIR/../lib.sh"
fesgen -g hip-flexion -t 0.01 -L "file://$PWD/x.lcm?mode=w" > out.txt || die "fesgen -L failed"
[ ! -s out.txt ] || die "stdout not empty with -L"; pass "nothing on stdout with -L"
[ -s x.lcm ] || die "no log written"; pass "log written"
n=$(grep -a -o MSK_EXCITATION x.lcm | wc -l)
[ "$n" -eq 11 ] || die "want 11 messages (0..0.01 s), found $n"; pass "11 messages on MSK_EXCITATION"
start=$(date +%s.%N)
fesgen -g hip-flexion -t 0.3 -d 0.01 -R -L "file://$PWD/y.lcm?mode=w" || die "-R failed"
el=$(awk -v a=$start -v b=$(date +%s.%N) 'BEGIN{print b - a}')
awk -v e=$el 'BEGIN { exit !(e >= 0.29) }' || die "-R: 0.3 s of signal took $el s"; pass "-R paces to the wall clock ($el s for 0.3 s)"
# one meaning per letter across the tools: -l reads LCM, -L publishes
expect_fail 2 "-l reads from LCM in msk's tools; fesgen publishes with -L URL" fesgen -g hip-flexion -l "file://$PWD/z.lcm?mode=w"
exit 0
