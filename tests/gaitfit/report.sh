# SPDX-License-Identifier: BSD-2-Clause
# Report numbers against closed forms: identical tables, a constant offset,
# (numbers are printed with %.10g: tolerances of 1e-7 deg are the print resolution)
# a phase-shifted sine (RMSE = A sqrt(1 - cos phi)), cycle normalisation
# with given and detected heel strikes, radians in .mot files.
. "$TESTDIR/../lib.sh"
# cycle tables: 0..100 %, A = 20 deg
awk -v OFMT=%.15g 'BEGIN { pi = atan2(0, -1); print "# cycle[%]\thip_flexion_r[deg]\tknee_angle_r[deg]\tankle_angle_r[deg]"
	for (k = 0; k <= 100; k++) { x = 2 * pi * k / 100; printf "%d\t%.15g\t%.15g\t%.15g\n", k, 20 * sin(x), 30 + 30 * cos(x), 5 * sin(2 * x) } }' > ref.tsv
awk -v OFMT=%.15g -v phi=0.3 'BEGIN { pi = atan2(0, -1); print "# cycle[%]\thip_flexion_r[deg]\tknee_angle_r[deg]\tankle_angle_r[deg]"
	for (k = 0; k <= 100; k++) { x = 2 * pi * k / 100; printf "%d\t%.15g\t%.15g\t%.15g\n", k, 20 * sin(x + phi), 32 + 30 * cos(x), 5 * sin(2 * x) } }' > sim.tsv
gaitfit -f ref.tsv ref.tsv > same.tsv || die "identical run failed"
for j in hip_flexion_r knee_angle_r ankle_angle_r; do
	near "$(awk -v OFMT=%.15g -v j=$j '$1 == j { print $2 }' same.tsv)" 0 0 "identical $j: RMSE"
	near "$(awk -v OFMT=%.15g -v j=$j '$1 == j { print $3 }' same.tsv)" 0 0 "identical $j: NMSE"
	near "$(awk -v OFMT=%.15g -v j=$j '$1 == j { print $4 }' same.tsv)" 1 0 "identical $j: R^2"
done
grep -q '^# joint	rmse\[deg\]	nmse\[%\]	r2	peak_error\[deg\]	peak_phase\[%\]	n_cycles$' same.tsv || die "report header"
pass "report header"
gaitfit -f ref.tsv sim.tsv > rep.tsv || die "run failed"
# 101 points include both ends (the same phase twice): the mean square of
# (sin(x+phi) - sin x)^2 over k = 0..100 is (100 (1 - cos phi) + 2 (sin phi)^2 ... ) / 101;
# computed here independently by awk
want=$(awk -v OFMT=%.15g -v phi=0.3 'BEGIN { pi = atan2(0, -1); for (k = 0; k <= 100; k++) { x = 2 * pi * k / 100; d = 20 * (sin(x + phi) - sin(x)); s += d * d }; print sqrt(s / 101) }')
near "$(awk -v OFMT=%.15g '$1 == "hip_flexion_r" { print $2 }' rep.tsv)" "$want" 1e-7 "phase-shifted sine: RMSE (sampled)"
near "$(awk -v OFMT=%.15g '$1 == "hip_flexion_r" { print $2 }' rep.tsv)" "$(awk -v OFMT=%.15g 'BEGIN { print 20 * sqrt(1 - cos(0.3)) }')" 0.02 "phase-shifted sine: RMSE ~ A sqrt(1 - cos phi)"
near "$(awk -v OFMT=%.15g '$1 == "knee_angle_r" { print $2 }' rep.tsv)" 2 1e-12 "offset 2 deg: RMSE 2"
near "$(awk -v OFMT=%.15g '$1 == "knee_angle_r" { print $5 }' rep.tsv)" 2 1e-12 "offset 2 deg: peak error 2"
near "$(awk -v OFMT=%.15g '$1 == "ankle_angle_r" { print $2 }' rep.tsv)" 0 1e-12 "unchanged ankle: RMSE 0"
near "$(awk -v OFMT=%.15g '$1 == "hip_flexion_r" { print $7 }' rep.tsv)" 1 0 "n_cycles 1"
# NMSE kinds on the knee offset: var = 100 * 4 / var(ref); energy = 100 * 4 / mean(ref^2)
v=$(awk -v OFMT=%.15g '!/^#/ { s += $3; q += $3 * $3; n++ } END { m = s / n; print 400 / (q / n - m * m) }' ref.tsv)
e=$(awk -v OFMT=%.15g '!/^#/ { q += $3 * $3; n++ } END { print 400 / (q / n) }' ref.tsv)
near "$(gaitfit -f ref.tsv -N var sim.tsv | awk -v OFMT=%.15g '$1 == "knee_angle_r" { print $3 }')" "$v" 1e-7 "-N var"
near "$(gaitfit -f ref.tsv -N energy sim.tsv | awk -v OFMT=%.15g '$1 == "knee_angle_r" { print $3 }')" "$e" 1e-7 "-N energy"
near "$(gaitfit -f ref.tsv -N range sim.tsv | awk -v OFMT=%.15g '$1 == "knee_angle_r" { print $3 }')" "$(awk -v OFMT=%.15g 'BEGIN { print 100 * 4 / 3600 }')" 1e-7 "-N range (range 60 deg)"
near "$(gaitfit -f ref.tsv -N nrmse sim.tsv | awk -v OFMT=%.15g '$1 == "knee_angle_r" { print $3 }')" "$(awk -v OFMT=%.15g 'BEGIN { print 100 * 2 / 60 }')" 1e-7 "-N nrmse"
# a time table, 60 Hz, two cycles of T = 1.1 s from t = 0.27 s, knee in radians (.mot inDegrees=no)
awk -v OFMT=%.15g 'BEGIN { pi = atan2(0, -1); T = 1.1; t0 = 0.27; n = 0
	for (i = 0; i <= 160; i++) n++
	print "Coordinates\nversion=1\nnRows=" n "\nnColumns=5\ninDegrees=no\nendheader"
	print "time\thip_flexion_r\tknee_angle_r\tankle_angle_r\tgrf_vy"
	for (i = 0; i <= 160; i++) { t = i / 60; x = 2 * pi * (t - t0) / T; p = (t - t0) / T - int((t - t0) / T + 10) + 10
		printf "%.15g\t%.15g\t%.15g\t%.15g\t%.15g\n", t, 20 * sin(x) * pi / 180, (30 + 30 * cos(x)) * pi / 180, 5 * sin(2 * x) * pi / 180, 700 * p } }' > walk.mot
gaitfit -f ref.tsv -e 0.27,1.37,2.47 walk.mot > t.tsv || die "time table run failed: $(cat t.tsv)"
for j in hip_flexion_r knee_angle_r ankle_angle_r; do
	near "$(awk -v OFMT=%.15g -v j=$j '$1 == j { print $2 }' t.tsv)" 0 1e-3 "radians .mot, -e: $j RMSE ~ 0 (spline resampling)"
done
near "$(awk -v OFMT=%.15g '$1 == "hip_flexion_r" { print $7 }' t.tsv)" 2 0 "two cycles found"
# detected: grf_vy rises linearly through 70 N at t0 + 0.1 T + k T
gaitfit -v -f ref.tsv -H grf_vy:70 walk.mot > h.tsv 2> h.err || die "-H run failed: $(cat h.err)"
grep -q 'heel strikes (grf_vy rising through 70): 0.38.* 1.48.*' h.err || die "detected strikes: $(cat h.err)"
pass "-H detects 0.38, 1.48 s"
# the phase-shift by 0.1 cycle = 36 deg: hip RMSE 20 sqrt(1 - cos(36 deg)) (sampled on 101 points)
want=$(awk -v OFMT=%.15g 'BEGIN { pi = atan2(0, -1); for (k = 0; k <= 100; k++) { x = 2 * pi * k / 100; d = 20 * (sin(x + 0.2 * pi) - sin(x)); s += d * d }; print sqrt(s / 101) }')
near "$(awk -v OFMT=%.15g '$1 == "hip_flexion_r" { print $2 }' h.tsv)" "$want" 1e-3 "-H: detected strikes 0.1 T late: hip RMSE of a 36 deg phase shift"
# -o writes atomically; -X negates a SIM joint
gaitfit -f ref.tsv -o out.tsv sim.tsv || die "-o failed"
same_data out.tsv rep.tsv || die "-o differs from stdout"; pass "-o = stdout"
awk -v OFMT=%.15g -F'\t' -v OFS='\t' '/^#/ { print; next } { $3 = sprintf("%.17g", -$3); print }' ref.tsv > neg.tsv
near "$(gaitfit -f ref.tsv -X knee_angle_r neg.tsv | awk -v OFMT=%.15g '$1 == "knee_angle_r" { print $2 }')" 0 0 "-X negates the knee"
# Table 10 mode prints the paper's numbers
gaitfit -T normal -f ref.tsv ref.tsv > t10.tsv || die "-T failed"
near "$(awk -v OFMT=%.15g '$1 == "HFE" { print $3 }' t10.tsv)" 2.222 0 "-T normal: paper HFE RMSE"
near "$(awk -v OFMT=%.15g '$1 == "KFE" { print $5 }' t10.tsv)" 0.752 0 "-T normal: paper KFE NMSE"
near "$(awk -v OFMT=%.15g '$1 == "AFE" { print $3 }' t10.tsv)" 0.9619 0 "-T normal: paper AFE RMSE"
gaitfit -T ms -f ref.tsv ref.tsv > t10.tsv || die "-T ms failed"
near "$(awk -v OFMT=%.15g '$1 == "HFE" { print $3 }' t10.tsv)" 2.542 0 "-T ms: paper HFE RMSE"
near "$(awk -v OFMT=%.15g '$1 == "KFE" { print $5 }' t10.tsv)" 1.733 0 "-T ms: paper KFE NMSE"
[ "$(awk -v OFMT=%.15g '$1 == "AFE" { print $3 }' t10.tsv)" = NaN ] || die "-T ms: AFE RMSE should be NaN"; pass "-T ms: AFE RMSE not given"
# implied energy NMSE of the paper's knee RMSE against the ref: 100 2.793^2 / mean(ref^2)
near "$(gaitfit -T normal -f ref.tsv ref.tsv | awk -v OFMT=%.15g '$1 == "KFE" { print $13 }')" "$(awk -v OFMT=%.15g '!/^#/ { q += $3 * $3; n++ } END { print 100 * 2.793 ^ 2 / (q / n) }' ref.tsv)" 1e-7 "-T: implied.energy"
# the shipped references by name
gaitfit -f normal "$MSK_SHAREDIR/data/gait_normal.tsv" > n.tsv || die "-r normal failed"
near "$(awk -v OFMT=%.15g '$1 == "knee_angle_r" { print $2 }' n.tsv)" 0 1e-7 "-r normal resolves to the shipped table"
