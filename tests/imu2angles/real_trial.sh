# SPDX-License-Identifier: BSD-2-Clause
# A real IMU trial: OpenSense's Xsens walking data (../shared/reference/imu/,
# read in place, never copied) through imu2angles the way OpenSense sets it
# up (imuPlacer_Setup.xml): calibration from placement_orientations.sto,
# heading from the torso sensor's z axis, sensor-to-OpenSim rotation -90 deg
# about X.  Checked against the model and against normative gait data:
# - every angle inside the model's coordinate range (coords.tsv min..max; the
#   left leg is the mirrored right one, same ranges);
# - right and left cycles detected (-n) at a plausible cadence, both sides
#   alike: 70-140 steps/min, a band around normal adults' 112 +- 9 steps/min
#   at free speed (Kadaba, Ramakrishnan & Wootten 1990, J Orthop Res 8:383)
#   wide enough for slow walking (this subject: about 83 steps/min);
# - the sagittal range of motion of both legs, median over the cycles that
#   start inside OpenSense's analysis window 10.5-17 s
#   (imuInverseKinematics_Setup.xml), within normative bands: hip flexion
#   30-50 deg, knee 50-75 deg, ankle 20-40 deg (Perry & Burnfield, Gait
#   Analysis, 2nd ed. 2010: hip 30 deg flexion to 10 deg extension, knee 0-60
#   deg, ankle 10 deg dorsi- to 20 deg plantarflexion; Kadaba et al. 1990,
#   Fig. 5: hip ~43, knee ~60, ankle ~30 deg);
# - bad input: a calibration file without a sensor the trial has.
. "$TESTDIR/../lib.sh"
D=$SHARED/reference/imu
[ -f "$D/walking_orientations.sto" ] && [ -f "$D/placement_orientations.sto" ] || skip "no $D (../shared absent)"
set -- -S "$D/placement_orientations.sto" -H torso_imu:z -O -1.5707963267948966,0,0
imu2angles "$@" -o angles.tsv "$D/walking_orientations.sto" 2> err.txt || die "imu2angles on the trial: $(cat err.txt)"
[ "$(grep -vc '^#' angles.tsv)" -eq 2432 ] || die "2432 rows (the trial's samples): $(grep -vc '^#' angles.tsv)"
pass "2432 rows of angles"
# every angle inside its range
awk -F'\t' 'FNR == NR { if ($0 !~ /^#/) { lo[$1] = $5; hi[$1] = $6 }; next }
	/^# / { sub(/^# /, ""); for (i = 1; i <= NF; i++) { h = $i; sub(/\[.*/, "", h); if (!(h in lo)) sub(/_l$/, "_r", h); name[i] = h }; next }
	/^#/ { next }
	{ for (i = 2; i <= NF; i++) { n++; v = $i + 0
		if (!(name[i] in lo)) { print "no range for " name[i]; bad = 1; exit }
		if (v < lo[name[i]] - 1e-9 || v > hi[name[i]] + 1e-9) { print name[i] " = " v " at t = " $1 " outside " lo[name[i]] ".." hi[name[i]]; bad = 1; exit } } }
	END { if (!bad) print n " angles"; exit bad }' "$MSK_SHAREDIR/models/default/coords.tsv" angles.tsv > range.txt ||
	die "angles outside the model's ranges: $(cat range.txt)"
pass "every angle inside its coordinate range ($(cat range.txt))"
# the knee reaches its lower limit: without the bounds (-U) it goes below (the old -9 deg)
imu2angles "$@" -U "$D/walking_orientations.sto" > free.tsv || die "-U"
kmin=$(col free.tsv knee_angle_r | sort -g | head -1)
awk -v k="$kmin" 'BEGIN { exit !(k < -1) }' || die "unbounded knee minimum $kmin: expected below -1 deg"
kb=$(col angles.tsv knee_angle_r | sort -g | head -1)
near "$kb" 0 1e-12 "bounded knee minimum = its lower limit 0 deg (unbounded: $kmin deg)"
# cycles of both legs: cadence and sagittal ranges
for s in r l; do
	imu2angles "$@" -n -e tibia_${s}_imu -o cyc_$s.tsv "$D/walking_orientations.sto" || die "-n -e tibia_${s}_imu"
	awk -F'\t' -v s=$s '
		/^# / { sub(/^# /, ""); for (i = 1; i <= NF; i++) { h = $i; sub(/\[.*/, "", h); c[h] = i }; next }
		/^#/ { next }
		{ k = $1; if ($2 == 0) t0[k] = $3; if ($2 == 100) t1[k] = $3
		  for (j = 1; j <= 3; j++) { v = $c[J[j] s] + 0
			if (!((k, j) in mn) || v < mn[k, j]) mn[k, j] = v; if (!((k, j) in mx) || v > mx[k, j]) mx[k, j] = v }
		  if (k > nk) nk = k }
		BEGIN { J[1] = "hip_flexion_"; J[2] = "knee_angle_"; J[3] = "ankle_angle_" }
		END { for (k = 1; k <= nk; k++) if (t0[k] >= 10.5 && t0[k] <= 17) {
			printf "%.6f", t1[k] - t0[k]; for (j = 1; j <= 3; j++) printf " %.6f", mx[k, j] - mn[k, j]; print "" } }' \
		cyc_$s.tsv > rom_$s.txt
	nc=$(wc -l < rom_$s.txt)
	[ "$nc" -ge 3 ] || die "$s: $nc cycles start in 10.5-17 s, want at least 3"
	pass "$s: $nc cycles start inside 10.5-17 s"
	med() { cut -d' ' -f"$1" rom_$s.txt | sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
	stride=$(med 1)
	cad=$(awk -v t="$stride" 'BEGIN { printf "%.1f", 120 / t }')
	near "$cad" 105 35 "$s: cadence [steps/min] from the median stride $stride s (70-140)"
	eval "cad_$s=$cad"
	near "$(med 2)" 40 10 "$s: hip flexion range of motion [deg] (30-50)"
	near "$(med 3)" 62.5 12.5 "$s: knee flexion range of motion [deg] (50-75)"
	near "$(med 4)" 30 10 "$s: ankle range of motion [deg] (20-40)"
done
near "$cad_r" "$cad_l" 5 "right and left cadence alike [steps/min]"
# bad input: the calibration file lacks a sensor of the trial
awk -F'\t' 'BEGIN { OFS = "\t" } NF > 1 { NF = NF - 1 } { print }' "$D/placement_orientations.sto" > cal_short.sto
expect_fail 1 "cal_short.sto:6: no orientation for sensor 'calcn_l_imu'" \
	imu2angles -S cal_short.sto -H torso_imu:z -O -1.5707963267948966,0,0 -o x.tsv "$D/walking_orientations.sto"
[ ! -e x.tsv ] || die "a failed calibration left x.tsv"; pass "no output file after the failure"
awk -F'\t' 'BEGIN { OFS = "\t" } NR == 7 { $3 = "0.5,0.5,0.5,x" } { print }' "$D/placement_orientations.sto" > cal_bad.sto
expect_fail 1 "cal_bad.sto:7:3: column 'pelvis_imu': expected a quaternion" \
	imu2angles -S cal_bad.sto -H torso_imu:z "$D/walking_orientations.sto"
expect_fail 2 "give either -s T0:T1 or -S FILE" imu2angles -s 0:1 -S cal_bad.sto "$D/walking_orientations.sto"
expect_fail 2 "-O: expected three angles" imu2angles -O 1,2 "$D/walking_orientations.sto"
echo "$N_OK checks"
