# SPDX-License-Identifier: BSD-2-Clause
# imu2angles: bad input and usage: exit codes and messages with the place.
. "$TESTDIR/../lib.sh"
mk() {   # mk FILE [awk edit] -> a still two-sensor quaternion table, 2 s at 100 Hz
	awk -v edit="${2:-}" 'BEGIN { OFS = "\t"; print "# time[s]\tpelvis.qw\tpelvis.qx\tpelvis.qy\tpelvis.qz\tthigh.qw\tthigh.qx\tthigh.qy\tthigh.qz"
		for (k = 0; k <= 200; k++) { t = k / 100; q = 1
			if (edit == "norm" && k == 150) q = 1.002
			if (edit == "gap" && k >= 150) t += 0.2
			if (edit == "back" && k == 120) t = 1.0
			printf "%.2f\t1\t0\t0\t0\t%s\t0\t0\t0\n", t, q } }' > "$1"
}
mk ok.tsv
imu2angles -w y ok.tsv > /dev/null || die "the good table fails"
pass "good table"
mk norm.tsv norm
expect_fail 1 'norm.tsv:152:6: sensor .thigh.: quaternion norm 1.002 is not 1' imu2angles -w y norm.tsv
mk gap.tsv gap
expect_fail 1 'gap.tsv:152:1: time gap of 0.21 s' imu2angles -w y gap.tsv
mk back.tsv back
expect_fail 1 'back.tsv:122:1: time 1 is not after the previous 1.19' imu2angles -w y back.tsv
cut -f1-8 ok.tsv > miss.tsv
expect_fail 1 "missing column 'thigh.qz'" imu2angles -w y miss.tsv
sed '1s/thigh/wrist/g' ok.tsv > unk.tsv
expect_fail 1 "sensor 'wrist': no body" imu2angles -w y unk.tsv
printf 'time\tpelvis_imu\tfemur_r_imu\n' > /dev/null
printf 'DataType=Quaternion\nendheader\ntime\tpelvis_imu\tfemur_r_imu\n0\t1,0,0,0\t1,0,0\n' > bad.sto
expect_fail 1 "bad.sto:4:3: column 'femur_r_imu': expected a quaternion 'w,x,y,z'" imu2angles bad.sto
# /dev/full on stdout only: -o /dev/full would rename a temporary file over the device (as root)
expect_fail 1 'write error' sh -c 'imu2angles -w y ok.tsv > /dev/full'
expect_fail 2 'usage' imu2angles -b x ok.tsv
expect_fail 2 'usage' imu2angles -s 2:1 ok.tsv
expect_fail 2 'usage' imu2angles -w q ok.tsv
expect_fail 1 '-n: no tibia_r sensor' imu2angles -n -w y ok.tsv
# no half-written output file on failure
expect_fail 1 'quaternion norm' imu2angles -w y -o out.tsv norm.tsv
[ ! -e out.tsv ] || die "out.tsv left behind"
ls out.tsv.tmp* > /dev/null 2>&1 && die "temporary file left behind"
pass "no output file after a failure"
