# SPDX-License-Identifier: BSD-2-Clause
# imu2angles: quaternion input in closed form.  World = ground (-w y); the
# pelvis sensor stays at identity; the femur sensor turns about z by
# theta(t) = 30 sin(2 pi t / 1.1) deg after a still second, then about
# its x by 10 deg * sin: hip_flexion = theta, hip_adduction = phi exactly.
. "$TESTDIR/../lib.sh"
awk 'BEGIN { pi = 3.14159265358979; OFS = "\t"
	print "# time[s]", "pelvis.qw", "pelvis.qx", "pelvis.qy", "pelvis.qz", "thigh.qw", "thigh.qx", "thigh.qy", "thigh.qz"
	for (k = 0; k <= 300; k++) { t = k / 100; s = t < 1 ? 0 : sin(2 * pi * (t - 1) / 1.1)
		th = 30 * s * pi / 180; ph = 10 * s * pi / 180
		# q = qz(th) * qx(ph)
		cz = cos(th / 2); sz = sin(th / 2); cx = cos(ph / 2); sx = sin(ph / 2)
		printf "%.4f\t1\t0\t0\t0\t%.15f\t%.15f\t%.15f\t%.15f\n", t, cz * cx, cz * sx, sz * sx, sz * cx } }' > q.tsv
imu2angles -w y q.tsv > a.tsv || die "imu2angles failed: $(cat err.txt 2>/dev/null)"
head -3 a.tsv | grep -q '^# time\[s\]	hip_flexion_r\[deg\]	hip_adduction_r\[deg\]	hip_rotation_r\[deg\]$' || die "header: $(grep '^# ' a.tsv)"
pass "header: time, hip_flexion_r, hip_adduction_r, hip_rotation_r"
[ "$(grep -vc '^#' a.tsv)" -eq 301 ] || die "rows: $(grep -vc '^#' a.tsv)"
pass "one output row per input row (301)"
err=$(awk -F'\t' '!/^#/ { pi = 3.14159265358979; s = $1 < 1 ? 0 : sin(2 * pi * ($1 - 1) / 1.1)
	d1 = $2 - 30 * s; d2 = $3 - 10 * s; d3 = $4; d = (d1 < 0 ? -d1 : d1); if (d2 < 0) d2 = -d2; if (d3 < 0) d3 = -d3
	if (d2 > d) d = d2; if (d3 > d) d = d3; if (d > m) m = d } END { printf "%.3g", m }' a.tsv)
near "$err" 0 1e-6 "max |error| of hip flexion/adduction/rotation [deg]"
# the same through an OpenSense .sto table ("w,x,y,z" cells)
awk -F'\t' 'BEGIN { print "DataRate=100.000000\nDataType=Quaternion\nversion=3\nOpenSimVersion=4.1\nendheader\ntime\tpelvis_imu\tfemur_r_imu" }
	!/^#/ { printf "%s\t%s,%s,%s,%s\t%s,%s,%s,%s\n", $1, $2, $3, $4, $5, $6, $7, $8, $9 }' q.tsv > q.sto
imu2angles -w y -o a.mot q.sto || die "imu2angles .sto -> .mot failed"
grep -q '^inDegrees=yes' a.mot || die "a.mot lacks inDegrees=yes"
pass ".sto in, .mot out with inDegrees=yes"
v=$(awk 'f && $1 + 0 == 1.27 { print $2 } /^time/ { f = 1 }' a.mot)
w=$(awk 'BEGIN { printf "%.10f", 30 * sin(2 * 3.14159265358979 * 0.27 / 1.1) }')
near "$v" "$w" 1e-6 ".sto input: hip_flexion_r at t = 1.27 s"
# calibration pose -p: angles are offset by the given values
imu2angles -w y -p hip_flexion_r=5 q.tsv > b.tsv || die "imu2angles -p failed"
v=$(col b.tsv hip_flexion_r | sed -n 1p)
near "$v" 5 1e-9 "-p hip_flexion_r=5: hip flexion 5 deg in the calibration pose"
# LCM out: msk_state_t on MSK_STATE, one message per row, into an LCM log file
imu2angles -w y -L "file://$PWD/s.log?mode=w" q.tsv > /dev/null || die "imu2angles -L failed"
[ "$(grep -a -o MSK_STATE s.log | wc -l)" -eq 301 ] || die "s.log: $(grep -a -o MSK_STATE s.log | wc -l) MSK_STATE events, want 301"
pass "-L file://: 301 msk_state_t events on MSK_STATE"
