# SPDX-License-Identifier: BSD-2-Clause
# Bad input: exit code and message; no output file left behind; /dev/full.
. "$TESTDIR/../lib.sh"
expect_fail 1 "unknown muscle or group 'nosuch'" fesgen -g nosuch
expect_fail 1 "unknown muscle or group 'hip-flex'" fesgen -g hip-flex
expect_fail 1 "-a: unknown muscle or group 'soleuss'" fesgen -g hip-flexion -a soleuss
expect_fail 1 "-A: unknown muscle or group 'nosuch'" fesgen -g hip-flexion -A nosuch=0.5
expect_fail 1 "addbrev_r is both agonist and antagonist" fesgen -g hip-flexion -a hip-adduction
expect_fail 2 "period must be positive, found -1" fesgen -g hip-flexion -P -1
expect_fail 2 "duty (pulse width) must be in (0, 1\], found 0" fesgen -g hip-flexion -w 0
expect_fail 2 "duty (pulse width) must be in (0, 1\], found 1.5" fesgen -g hip-flexion -w 1.5
expect_fail 2 "-A: 1.5 outside \[0, 1\]" fesgen -g hip-flexion -A 1.5
expect_fail 2 "-A: -0.2 outside \[0, 1\]" fesgen -g hip-flexion -A soleus=-0.2
expect_fail 2 "rise + fall" fesgen -g hip-flexion -E 0.8:0.5
expect_fail 2 "-P: bad number 'x'" fesgen -g hip-flexion -P x
expect_fail 2 "-p: bad number 'x'" fesgen -g hip-flexion -p x
expect_fail 2 "nothing to generate" fesgen
expect_fail 2 "-T and -W modify a profile" fesgen -g hip-flexion -T 10
expect_fail 2 "-W: 120 outside" fesgen -G normal -W 120
expect_fail 2 "stimulation frequency must be positive" fesgen -g hip-flexion -i 50 -f 0
expect_fail 2 "usage:" fesgen -g hip-flexion extra
expect_fail 1 "unknown muscle or group 'nosuch'" fesgen -g nosuch -o out.tsv
[ ! -e out.tsv ] || die "output file left behind"; pass "no output file after an error"
printf '# cycle[%%]\tsoleus_r.excitation[-]\n0\t0\n50\t1.5\n100\t0\n' > bad.tsv
expect_fail 1 "bad.tsv:3:2: column 'soleus_r.excitation': excitation must be in \[0, 1\], found 1.5" fesgen -G bad.tsv -M soleus
printf '# cycle[%%]\tsoleus_r.excitation[-]\n0\t0\n50\t0.5\n100\t0\n' > one.tsv
expect_fail 1 "one.tsv: no column 'tibant_r.excitation'" fesgen -G one.tsv -M soleus,tibant
sh -c 'fesgen -g hip-flexion > /dev/full' 2> err.txt; rc=$?
[ "$rc" -eq 1 ] || die "/dev/full: exit $rc"; grep -q "write error" err.txt || die "/dev/full: $(cat err.txt)"
pass "stdout on /dev/full: exit 1, write error"
fesgen -g hip-flexion -o ok.tsv && [ -s ok.tsv ] && ! ls | grep -q 'ok.tsv.tmp' || die "-o"; pass "-o writes the file, no temporary left"
exit 0
