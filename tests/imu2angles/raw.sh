# SPDX-License-Identifier: BSD-2-Clause
# imu2angles: raw 9-axis input, closed form.  Both sensors lie flat
# (accelerometer (0,0,g), x to magnetic north); the thigh sensor turns about
# the vertical at 0.5 rad/s between 1.2 and 2.2 s (after the still first second that calibrates) (gyroscope 0.5 rad/s about z,
# magnetometer turning with it); the femur turns about the ground's y:
# hip_rotation goes to 0.5 rad = 28.6479 deg, flexion/adduction stay 0.
. "$TESTDIR/../lib.sh"
awk 'BEGIN { OFS = "\t"; pi = 3.14159265358979; g = 9.80665; mx = cos(60 * pi / 180); mz = -sin(60 * pi / 180)
	printf "# time[s]"
	split("pelvis femur_r", s, " ")
	for (i = 1; i <= 2; i++) printf "\t%s.gx[rad/s]\t%s.gy[rad/s]\t%s.gz[rad/s]\t%s.ax[m/s^2]\t%s.ay[m/s^2]\t%s.az[m/s^2]\t%s.mx\t%s.my\t%s.mz", s[i], s[i], s[i], s[i], s[i], s[i], s[i], s[i], s[i]
	printf "\n"
	for (k = 0; k <= 300; k++) { t = k / 100
		w = (k > 120 && k < 220) ? 0.5 : (k == 120 || k == 220) ? 0.25 : 0
		p = k <= 120 ? 0 : k >= 220 ? 0.5 : 0.5 * (t - 1.2)
		printf "%.2f\t0\t0\t0\t0\t0\t%.6f\t%.12f\t0\t%.12f", t, g, mx, mz
		printf "\t0\t0\t%.12f\t0\t0\t%.6f\t%.12f\t%.12f\t%.12f\n", w, g, mx * cos(p), -mx * sin(p), mz } }' > raw.tsv
imu2angles -b 0 raw.tsv > a.tsv 2> err.txt || die "imu2angles failed: $(cat err.txt)"
last=$(grep -v '^#' a.tsv | tail -1)
near "$(echo "$last" | cut -f4)" 28.64788976 1e-6 "-b 0 (gyroscope alone): hip_rotation after 1 s at 0.5 rad/s [deg]"
# with the filter's correction the normalised gradient chatters by up to 2 beta dt
imu2angles raw.tsv > c.tsv || die "imu2angles failed"
near "$(grep -v '^#' c.tsv | tail -1 | cut -f4)" 28.64788976 0.01146 "-b 0.01: within 2 beta dt = 0.0115 deg"
near "$(echo "$last" | cut -f2)" 0 1e-6 "hip_flexion stays 0"
near "$(echo "$last" | cut -f3)" 0 1e-6 "hip_adduction stays 0"
mid=$(awk -F'\t' '$1 == "1.7" { print $4 }' a.tsv)
near "$mid" 14.32394488 1e-3 "hip_rotation at 1.7 s [deg]"
# gyroscope in deg/s gives the same
sed '1s/\[rad\/s\]/[deg\/s]/g' raw.tsv | awk -F'\t' 'BEGIN { OFS = "\t"; OFMT = CONVFMT = "%.17g" } /^#/ { print; next } { $13 = $13 * 180 / 3.14159265358979; print }' > rawd.tsv
imu2angles -b 0 rawd.tsv > b.tsv || die "deg/s input failed"
near "$(grep -v '^#' b.tsv | tail -1 | cut -f4)" 28.64788976 1e-6 "gyroscope column in [deg/s]"
