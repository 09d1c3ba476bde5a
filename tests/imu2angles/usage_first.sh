# SPDX-License-Identifier: BSD-2-Clause
# A usage error is found before anything is written: -H with a bad axis or a
# sensor the input does not have exits 2 with nothing on stdout (no header).
. "$TESTDIR/../lib.sh"
awk 'BEGIN { OFS = "\t"; print "# time[s]\tpelvis.qw\tpelvis.qx\tpelvis.qy\tpelvis.qz\tthigh.qw\tthigh.qx\tthigh.qy\tthigh.qz"
	for (k = 0; k <= 200; k++) printf "%.2f\t1\t0\t0\t0\t1\t0\t0\t0\n", k / 100 }' > ok.tsv
imu2angles -w y -H pelvis:x ok.tsv > good.tsv || die "-H pelvis:x"
[ "$(grep -vc '^#' good.tsv)" -eq 201 ] || die "-H pelvis:x: 201 rows"; pass "-H pelvis:x: 201 rows"
for h in pelvis:q pelvis nosuch:x :x; do
	imu2angles -w y -H "$h" ok.tsv > out.txt 2> err.txt
	st=$?
	[ $st -eq 2 ] || die "-H $h: exit $st, want 2: $(cat err.txt)"
	grep -q -- "-H $h: expected SENSOR:AXIS" err.txt || die "-H $h: message: $(cat err.txt)"
	[ ! -s out.txt ] || die "-H $h: wrote to stdout before the usage error: $(head -2 out.txt)"
	pass "-H $h: exit 2, nothing on stdout"
done
imu2angles -w y -H pelvis:q -o o.tsv ok.tsv 2> /dev/null
[ ! -e o.tsv ] && ! ls o.tsv.tmp* > /dev/null 2>&1 || die "-H pelvis:q -o o.tsv: output file left"
pass "-H pelvis:q -o: no file"
exit 0
