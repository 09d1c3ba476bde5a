#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# 40-imu.sh -- report step: a real IMU trial (OpenSense's Xsens walking data,
# ../shared/reference/imu/, read in place) through imu2angles set up as
# OpenSense's imuPlacer_Setup.xml: calibration file, torso heading, -90 deg
# about X.  Text to stdout (cadence, sagittal ranges of motion per side over
# OpenSense's analysis window 10.5-17 s); angles, cycles and a plot in
# report/imu/.  Skipped with a message when ../shared is absent.
# Needs MSK_BIN, MSK_SHAREDIR; gnuplot optional.
set -eu
B=${MSK_BIN:?}
D=../shared/reference/imu
O=report/imu
echo "== a real IMU trial: OpenSense's Xsens walking data through imu2angles: $O/ =="
if [ ! -f "$D/walking_orientations.sto" ] || [ ! -f "$D/placement_orientations.sto" ]; then
	echo "  (skipped: no $D; the trial is in the reference material beside the clone)"
	exit 0
fi
mkdir -p "$O"
set -- -S "$D/placement_orientations.sto" -H torso_imu:z -R -1.5707963267948966,0,0
"$B/imu2angles" "$@" -o "$O/angles.tsv" "$D/walking_orientations.sto"
for s in r l; do "$B/imu2angles" "$@" -n -e tibia_${s}_imu -o "$O/cycles_$s.tsv" "$D/walking_orientations.sto"; done
echo "  calibration placement_orientations.sto, heading torso_imu z, sensor_to_opensim_rotations -90 deg about X;"
echo "  angles bounded by the model's ranges; cycles starting in 10.5-17 s (OpenSense's IK window):"
printf '  %-5s %6s %10s %14s %14s %14s\n' side cycles "steps/min" "hip ROM [deg]" "knee ROM [deg]" "ankle ROM [deg]"
for s in r l; do
	awk -F'\t' -v s=$s '
		BEGIN { J[1] = "hip_flexion_"; J[2] = "knee_angle_"; J[3] = "ankle_angle_" }
		/^# / { sub(/^# /, ""); for (i = 1; i <= NF; i++) { h = $i; sub(/\[.*/, "", h); c[h] = i }; next }
		/^#/ { next }
		{ k = $1; if ($2 == 0) t0[k] = $3; if ($2 == 100) t1[k] = $3; if (k > nk) nk = k
		  for (j = 1; j <= 3; j++) { v = $c[J[j] s] + 0
			if (!((k, j) in mn) || v < mn[k, j]) mn[k, j] = v; if (!((k, j) in mx) || v > mx[k, j]) mx[k, j] = v } }
		END { for (k = 1; k <= nk; k++) if (t0[k] >= 10.5 && t0[k] <= 17) { n++; T += t1[k] - t0[k]; for (j = 1; j <= 3; j++) R[j] += mx[k, j] - mn[k, j] }
			if (n) printf "  %-5s %6d %10.1f %14.1f %14.1f %14.1f\n", s == "r" ? "right" : "left", n, 120 * n / T, R[1] / n, R[2] / n, R[3] / n }' "$O/cycles_$s.tsv"
done
echo "  (means over those cycles; normal adults: about 112 steps/min, hip ~40, knee ~60, ankle ~30 deg:"
echo "   Kadaba et al. 1990, Perry & Burnfield 2010; tests/imu2angles/real_trial.sh checks the bands)"
if ! command -v gnuplot > /dev/null 2>&1; then echo "  (gnuplot not found: no plots)"; exit 0; fi
for s in r l; do   # a blank line after each cycle: gnuplot draws each one on its own
	awk -F'\t' '!/^#/ && $2 == 0 && NR > 1 && seen { print "" } !/^#/ { seen = 1 } { print }' "$O/cycles_$s.tsv" > "$O/.cycles_$s.dat"
done
for fmt in png svg; do
	gnuplot -e "angles='$O/angles.tsv'; cr='$O/.cycles_r.dat'; cl='$O/.cycles_l.dat'; out='$O/trial.$fmt'; fmt='$fmt'" mk/plots/imu.gp
done
rm -f "$O/.cycles_r.dat" "$O/.cycles_l.dat"
echo "  plot: $O/trial.png (.svg)"
