#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# 45-walk.sh -- report step: the muscle-driven walking fit (gaitfit -W: both
# legs, free pelvis, foot contact) of subject01 walk1, one right gait cycle:
# its figures against issue 10's bounds, both legs' sagittal angles against
# the tracked reference with the shipped normal cycle's +- 1 SD band, and the
# vertical and fore-aft ground reactions against the force plates.  Needs
# MSK_BIN, MSK_SHAREDIR and ../shared; gnuplot optional.
set -eu
B=${MSK_BIN:?}
S=${MSK_SHAREDIR:?}
O=report/walk
ref=$(cd "$(dirname "$0")/../../.." && pwd)/shared/reference/opensim
mkdir -p "$O"
echo "== muscle-driven walking (gaitfit -W): subject01 walk1, one cycle, $O/ =="
if [ ! -f "$ref/subject01_walk1_ik.mot" ] || [ ! -f "$ref/gait2392_pipeline/subject01_walk1_grf.xml" ]; then
	echo "  (no ../shared/reference/opensim here: skipped)"
	exit 0
fi
rc=0
"$B/gaitfit" -W -q -f "$ref/subject01_walk1_ik.mot" -X knee_angle_r,knee_angle_l -y "$ref/gait2392_pipeline/subject01_walk1_grf.xml" \
	-o "$O/excitation.tsv" -Q "$O/states.tsv" -O "$O/walk" -J "$O/model.msk" > "$O/report.tsv" 2> "$O/err.txt" || rc=$?
sed 's/^/  /' "$O/report.tsv"
[ "$rc" -eq 0 ] || echo "  (gaitfit exit $rc: $(tail -1 "$O/err.txt"))"
[ -s "$O/states.tsv" ] || exit 0
if ! command -v gnuplot > /dev/null 2>&1; then echo "  (gnuplot not found: no plots)"; exit 0; fi
# cycle %, simulated and reference hip, knee, ankle (right, left); the normal band
t0=$(awk -F'\t' '!/^#/ { print $1; exit }' "$O/states.tsv"); t1=$(awk -F'\t' '!/^#/ { t = $1 } END { print t }' "$O/states.tsv")
pick() { awk -F'\t' -v a="$t0" -v b="$t1" -v OFS='\t' '/^##/ { next } /^#/ { sub(/^# ?/, ""); for (i = 1; i <= NF; i++) { h = $i; sub(/\[.*$/, "", h); c[h] = i }; next }
	{ print 100 * ($1 - a) / (b - a), $c["hip_flexion_r"], $c["knee_angle_r"], $c["ankle_angle_r"], $c["hip_flexion_l"], $c["knee_angle_l"], $c["ankle_angle_l"] }' "$1"; }
pick "$O/states.tsv" > "$O/.sim"; pick "$O/walk.ref.tsv" > "$O/.ref"
paste "$O/.sim" "$O/.ref" > "$O/angles_plot.tsv"
awk -F'\t' -v a="$t0" -v b="$t1" -v OFS='\t' '/^##/ { next } /^#/ { sub(/^# ?/, ""); for (i = 1; i <= NF; i++) { h = $i; sub(/\[.*$/, "", h); c[h] = i }; next }
	{ print 100 * ($1 - a) / (b - a), $c["ground_force_vy"] + $c["1_ground_force_vy"], $c["plate_ground_force_vy"] + $c["plate_1_ground_force_vy"],
	  $c["ground_force_vx"] + $c["1_ground_force_vx"], $c["plate_ground_force_vx"] + $c["plate_1_ground_force_vx"] }' "$O/walk.grf.tsv" > "$O/grf_plot.tsv"
rm -f "$O/.sim" "$O/.ref"
for fmt in png svg; do
	gnuplot -e "a='$O/angles_plot.tsv'; g='$O/grf_plot.tsv'; band='$S/data/gait_normal.tsv'; out='$O/walk.$fmt'; fmt='$fmt'" mk/plots/walk.gp
done
echo "  plots: $O/walk.png|svg (angles against the reference and the normal band, ground reactions against the plates)"
