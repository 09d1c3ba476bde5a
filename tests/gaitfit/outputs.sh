# SPDX-License-Identifier: BSD-2-Clause
# Several outputs: two options naming one file are refused (exit 2, nothing
# written), and a run writes all its outputs or none (a write error on one
# leaves the others uncommitted).
. "$TESTDIR/../lib.sh"
for c in 0 2; do
	awk -v OFMT=%.15g -v c=$c 'BEGIN { pi = atan2(0, -1); print "# cycle[%]\thip_flexion_r[deg]\tknee_angle_r[deg]\tankle_angle_r[deg]"
		for (k = 0; k <= 100; k++) { x = 2 * pi * k / 100; printf "%d\t%.15g\t%.15g\t%.15g\n", k, 20 * sin(x) + c, 30 - 30 * cos(x) + 2 * c, 5 * sin(2 * x) } }' > "s$c.tsv"
done
# -o and -b the same file: one would overwrite the other
expect_fail 2 "-o and -b name the same file (x.tsv)" gaitfit -f s0.tsv -o x.tsv -b x.tsv s2.tsv
[ ! -e x.tsv ] || die "x.tsv written"; pass "-o x -b x: nothing written"
: > y.tsv; ln -s y.tsv ylink.tsv
expect_fail 2 "-o and -b name the same file" gaitfit -f s0.tsv -o y.tsv -b ylink.tsv s2.tsv
expect_fail 2 "-o and -Q name the same file (e.tsv)" gaitfit -F -f normal -n 0 -o e.tsv -Q e.tsv
[ ! -e e.tsv ] || die "e.tsv written"; pass "-F -o e -c e: nothing written"
# the report to -o, the band to /dev/full: -o is not committed
if [ -w /dev/full ]; then
	expect_fail 1 "write error" gaitfit -f s0.tsv -o rep.tsv -b /dev/full s2.tsv
	[ ! -e rep.tsv ] && ! ls rep.tsv.tmp* > /dev/null 2>&1 || die "-b /dev/full: -o rep.tsv committed"
	pass "-b /dev/full: no rep.tsv, no temporary file"
	expect_fail 1 "write error" gaitfit -F -f normal -n 0 -o exc.tsv -Q /dev/full
	[ ! -e exc.tsv ] && ! ls exc.tsv.tmp* > /dev/null 2>&1 || die "-F -c /dev/full: -o exc.tsv committed"
	pass "-F -c /dev/full: no exc.tsv, no temporary file"
fi
# both outputs when nothing fails
gaitfit -f s0.tsv -o rep.tsv -b band.tsv s2.tsv > /dev/null || die "-o and -b"
[ -s rep.tsv ] && [ "$(grep -vc '^#' band.tsv)" -eq 101 ] || die "-o rep.tsv and -b band.tsv (101 rows)"; pass "-o and -b both written"
exit 0
