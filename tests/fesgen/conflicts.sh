# SPDX-License-Identifier: BSD-2-Clause
# -G (a profile) with the train-only options -i, -S or the curves option -K:
# refused with a usage message (exit 2) and nothing on stdout, not ignored.
. "$TESTDIR/../lib.sh"
fesgen -G normal -n 1 > ok.tsv || die "fesgen -G normal"
[ "$(grep -vc '^#' ok.tsv)" -gt 0 ] || die "no rows from -G normal"; pass "-G normal alone runs"
for opt in "-i 30" "-S" "-K -M soleus"; do
	expect_fail 2 "-G (profile) takes no ${opt%% *}" fesgen -G normal $opt
	fesgen -G normal $opt > out.txt 2> /dev/null
	[ ! -s out.txt ] || die "-G normal $opt: wrote to stdout before refusing"
done
pass "-G with -i, -S, -K: nothing on stdout"
exit 0
