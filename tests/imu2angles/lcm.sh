# SPDX-License-Identifier: BSD-2-Clause
# imu2angles -l: msk_imu_t messages from LCM (file:// logs written by -P,
# memq:// for the idle timeout), against the same input as a table; the
# clean ends (end of the log, -t END, -W idle) and bad logs.
. "$TESTDIR/../lib.sh"
# quaternions in closed form (as quat.sh): hip_flexion = 30 sin, hip_adduction = 10 sin
awk 'BEGIN { pi = 3.14159265358979; OFS = "\t"
	print "# time[s]", "pelvis.qw", "pelvis.qx", "pelvis.qy", "pelvis.qz", "thigh.qw", "thigh.qx", "thigh.qy", "thigh.qz"
	for (k = 0; k <= 300; k++) { t = k / 100; s = t < 1 ? 0 : sin(2 * pi * (t - 1) / 1.1)
		th = 30 * s * pi / 180; ph = 10 * s * pi / 180
		cz = cos(th / 2); sz = sin(th / 2); cx = cos(ph / 2); sx = sin(ph / 2)
		printf "%.4f\t1\t0\t0\t0\t%.15f\t%.15f\t%.15f\t%.15f\n", t, cz * cx, cz * sx, sz * sx, sz * cx } }' > q.tsv
# -P records the input samples as an LCM log (and still computes the angles)
imu2angles -w y -P "file://$PWD/q.lcmlog?mode=w" q.tsv > a.tsv 2> err.txt || die "imu2angles -P failed: $(cat err.txt)"
[ "$(grep -a -o MSK_IMU q.lcmlog | wc -l)" -eq 301 ] || die "q.lcmlog: $(grep -a -o MSK_IMU q.lcmlog | wc -l) MSK_IMU events, want 301"
pass "-P file://: 301 msk_imu_t events on MSK_IMU"
imu2angles -w y -v -l "file://$PWD/q.lcmlog" > b.tsv 2> err.txt || die "imu2angles -l failed: $(cat err.txt)"
grep -q 'LCM MSK_IMU: 301 messages, end of the log' err.txt || die "-v: $(cat err.txt)"
pass "-l file://: 301 messages, stops at the end of the log"
same_data a.tsv b.tsv || die "-l output differs from the table run: $(diff a.tsv b.tsv | head -5)"
pass "quaternion input: -l output identical to the table run (header, 301 rows)"
err=$(awk -F'\t' '!/^#/ { pi = 3.14159265358979; s = $1 < 1 ? 0 : sin(2 * pi * ($1 - 1) / 1.1)
	d1 = $2 - 30 * s; d2 = $3 - 10 * s; d = (d1 < 0 ? -d1 : d1); if (d2 < 0) d2 = -d2; if (d2 > d) d = d2; if (d > m) m = d }
	END { printf "%.3g", m }' b.tsv)
near "$err" 0 1e-6 "-l: max |error| of hip flexion/adduction against the closed form [deg]"
# -t END, on both inputs: the rows up to END
imu2angles -w y -t 2 -l "file://$PWD/q.lcmlog" > c.tsv || die "-l -t 2 failed"
imu2angles -w y -t 2 q.tsv > d.tsv || die "-t 2 failed"
[ "$(grep -vc '^#' c.tsv)" -eq 201 ] && [ "$(col c.tsv time | tail -1)" = 2 ] || die "-t 2: $(grep -vc '^#' c.tsv) rows, last $(col c.tsv time | tail -1)"
same_data c.tsv d.tsv || die "-t 2: -l and table outputs differ"
pass "-t 2: 201 rows (0..2 s), the same from the log and the table"
# raw 9-axis (as raw.sh, gyroscope in deg/s: -P publishes rad/s)
awk 'BEGIN { OFS = "\t"; pi = 3.14159265358979; g = 9.80665; mx = cos(60 * pi / 180); mz = -sin(60 * pi / 180)
	printf "# time[s]"
	split("pelvis femur_r", s, " ")
	for (i = 1; i <= 2; i++) printf "\t%s.gx[deg/s]\t%s.gy[deg/s]\t%s.gz[deg/s]\t%s.ax[m/s^2]\t%s.ay[m/s^2]\t%s.az[m/s^2]\t%s.mx\t%s.my\t%s.mz", s[i], s[i], s[i], s[i], s[i], s[i], s[i], s[i], s[i]
	printf "\n"
	for (k = 0; k <= 300; k++) { t = k / 100
		w = (k > 120 && k < 220) ? 0.5 : (k == 120 || k == 220) ? 0.25 : 0
		p = k <= 120 ? 0 : k >= 220 ? 0.5 : 0.5 * (t - 1.2)
		printf "%.2f\t0\t0\t0\t0\t0\t%.6f\t%.12f\t0\t%.12f", t, g, mx, mz
		printf "\t0\t0\t%.15g\t0\t0\t%.6f\t%.12f\t%.12f\t%.12f\n", w * 180 / pi, g, mx * cos(p), -mx * sin(p), mz } }' > raw.tsv
imu2angles -b 0 -P "file://$PWD/r.lcmlog?mode=w" raw.tsv > ra.tsv || die "raw -P failed"
imu2angles -b 0 -l "file://$PWD/r.lcmlog" > rb.tsv 2> err.txt || die "raw -l failed: $(cat err.txt)"
same_data ra.tsv rb.tsv || die "raw: -l output differs from the table run"
pass "raw 9-axis input: -l output identical to the table run"
near "$(grep -v '^#' rb.tsv | tail -1 | cut -f4)" 28.64788976 1e-6 "raw -l, -b 0: hip_rotation after 1 s at 0.5 rad/s [deg]"
# -c: another channel for -P and -l; -L -C: msk_state_t on a chosen channel
imu2angles -w y -c WALK -P "file://$PWD/w.lcmlog?mode=w" q.tsv > /dev/null || die "-c WALK -P failed"
imu2angles -w y -c WALK -l "file://$PWD/w.lcmlog" -L "file://$PWD/s.lcmlog?mode=w" -C ANGLES > e.tsv || die "-c WALK -l failed"
same_data a.tsv e.tsv || die "-c WALK: output differs"
[ "$(grep -a -o ANGLES s.lcmlog | wc -l)" -eq 301 ] || die "s.lcmlog: $(grep -a -o ANGLES s.lcmlog | wc -l) ANGLES events"
pass "-c WALK in and out; -L -C ANGLES: 301 msk_state_t events"
expect_fail 1 'w.lcmlog: no event on channel MSK_IMU (301 events on other channels' imu2angles -w y -l "file://$PWD/w.lcmlog"
# -n on the whole record from the log (as cycles.sh)
awk 'BEGIN { OFS = "\t"; pi = 3.14159265358979
	print "# time[s]\tpelvis.qw\tpelvis.qx\tpelvis.qy\tpelvis.qz\tthigh.qw\tthigh.qx\tthigh.qy\tthigh.qz\tshank.qw\tshank.qx\tshank.qy\tshank.qz"
	for (k = 0; k <= 500; k++) { t = k / 100; s = t < 1 ? 0 : sin(2 * pi * (t - 1))
		a = 30 * s * pi / 360; b = 20 * s * pi / 360
		printf "%.2f\t1\t0\t0\t0\t%.15f\t0\t0\t%.15f\t%.15f\t0\t0\t%.15f\n", t, cos(a), sin(a), cos(b), sin(b) } }' > cy.tsv
imu2angles -w y -n -P "file://$PWD/cy.lcmlog?mode=w" cy.tsv > ca.tsv || die "-n -P failed"
imu2angles -w y -n -l "file://$PWD/cy.lcmlog" > cb.tsv || die "-n -l failed"
[ "$(grep -vc '^#' cb.tsv)" -eq 303 ] && same_data ca.tsv cb.tsv || die "-n -l: $(grep -vc '^#' cb.tsv) rows, or differs from the table run"
pass "-n -l: 3 cycles x 101 rows, identical to the table run"
# -W: a log replayed at its recorded pace (speed=1) pausing 1.5 s ends cleanly after 0.3 s idle
imu2angles -w y -P "file://$PWD/p1.lcmlog?mode=w" q.tsv > /dev/null || die "-P p1 failed"
sleep 1.5
imu2angles -w y -P "file://$PWD/p2.lcmlog?mode=w" q.tsv > /dev/null || die "-P p2 failed"
cat p1.lcmlog p2.lcmlog > p.lcmlog
imu2angles -w y -W 0.3 -v -l "file://$PWD/p.lcmlog?speed=1" > f.tsv 2> err.txt || die "-W 0.3 on a pausing log: $(cat err.txt)"
grep -q '301 messages, no message for -W s' err.txt && same_data a.tsv f.tsv || die "-W 0.3: $(cat err.txt); $(grep -vc '^#' f.tsv) rows"
pass "-W 0.3: the first 301 messages, then a clean end on the 1.5 s pause"
# read as fast as it can (speed=0 by default): the same log at once reaches the second part (time goes back)
expect_fail 1 'LCM MSK_IMU:302: time 0 is not after the previous 3' imu2angles -w y -l "file://$PWD/p.lcmlog"
# memq:// without a publisher: the bounded wait for the first message
expect_fail 1 'LCM MSK_IMU: no msk_imu_t message within 0.2 s (-W)' imu2angles -w y -W 0.2 -l memq://
# bad logs
: > empty.lcmlog
expect_fail 1 'empty.lcmlog: empty LCM log (no events)' imu2angles -w y -l "file://$PWD/empty.lcmlog"
head -c -10 q.lcmlog > trunc.lcmlog
expect_fail 1 'trunc.lcmlog: truncated LCM log: the .* bytes after event 300 are not a complete event' imu2angles -w y -l "file://$PWD/trunc.lcmlog"
[ ! -s out.txt ] || die "truncated log: rows written to stdout"
pass "truncated log: nothing on stdout"
printf 'not an LCM log\n' > text.lcmlog
expect_fail 1 'text.lcmlog: not an LCM log, or truncated' imu2angles -w y -l "file://$PWD/text.lcmlog"
expect_fail 1 'none.lcmlog: No such file' imu2angles -w y -l "file://$PWD/none.lcmlog"
# msk_state_t messages on MSK_IMU: not msk_imu_t
imu2angles -w y -L "file://$PWD/st.lcmlog?mode=w" -C MSK_IMU q.tsv > /dev/null || die "-L -C MSK_IMU failed"
expect_fail 1 "LCM MSK_IMU:1: not an msk_imu_t message" imu2angles -w y -l "file://$PWD/st.lcmlog"
[ "$(wc -l < err.txt)" -eq 1 ] || die "one line on stderr, not $(wc -l < err.txt)"
pass "a message of another type: one error line"
# the sensors change within the stream
sed '1s/thigh/shank/g' q.tsv > s.tsv
imu2angles -w y -P "file://$PWD/s.lcmlog2?mode=w" s.tsv > /dev/null || die "-P s failed"
cat q.lcmlog s.lcmlog2 > mix.lcmlog
expect_fail 1 "LCM MSK_IMU:302: sensor 2 is 'shank'; the first message had 'thigh'" imu2angles -w y -l "file://$PWD/mix.lcmlog"
expect_fail 1 'LCM MSK_IMU: fewer than 2 samples' imu2angles -w y -t 0.005 -l "file://$PWD/q.lcmlog"
expect_fail 1 'write error' sh -c "imu2angles -w y -l 'file://$PWD/q.lcmlog' > /dev/full"
expect_fail 1 "LCM MSK_IMU:302: sensor 2" imu2angles -w y -o out.tsv -l "file://$PWD/mix.lcmlog"
[ ! -e out.tsv ] && ! ls out.tsv.tmp* > /dev/null 2>&1 || die "-o: output left behind after an LCM input error"
pass "-o: no output file after an LCM input error"
# usage
expect_fail 2 'give either FILE or -l URL' imu2angles -l "file://$PWD/q.lcmlog" q.tsv
expect_fail 2 'mode=w would overwrite it' imu2angles -l "file://$PWD/q.lcmlog?mode=w"
[ "$(grep -a -o MSK_IMU q.lcmlog | wc -l)" -eq 301 ] || die "-l ...?mode=w touched the log"
pass "the log is intact after the refused mode=w"
expect_fail 2 '-W: expected a number > 0' imu2angles -W 0 -l memq://
expect_fail 2 '-t: expected a number' imu2angles -t x q.tsv
expect_fail 2 'no log file in the URL' imu2angles -l 'file://?speed=0'
