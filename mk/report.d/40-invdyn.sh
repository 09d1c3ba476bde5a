#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# 40-invdyn.sh -- report step: inverse dynamics of subject01 walk1 (joint
# moments and powers per kg over the right gait cycle beside approximate
# normative ranges of Winter 2009, pelvis residuals) and actuator sizing for
# normal gait (with the trial's ground reactions) and, open-chain, for the
# shipped normal and pathological (PwMS) cycles.  Needs MSK_BIN, MSK_SHAREDIR
# and ../shared for subject01; gnuplot optional.
set -eu
. "$(dirname "$0")/subject01.inc"
report_subject01 report/invdyn "inverse dynamics (invdyn): subject01 walk1"
X=$ref/gait2392_pipeline/subject01_walk1_grf.xml
IK=$ref/subject01_walk1_ik.mot
HS0=0.6182; HS1=1.8522   # right heel strikes (share/data/README)
echo "residuals, OpenSim's ID set-up (0.4-1.6 s, 6 Hz), imported gait2392 and the default model:"
"$B/invdyn" -m "$ref/gait2392_thelen2003muscle.osim" -x "$X" -t 0.4:1.6 -o "$O/gait2392_id.sto" "$IK" 2>&1 | sed 's/^invdyn: /  gait2392: /'
"$B/invdyn" -X knee_angle_r,knee_angle_l -x "$X" -t 0.4:1.6 -o "$O/default_id.sto" "$IK" 2>&1 | sed 's/^invdyn: /  default:  /'
"$B/invdyn" -q -n -m "$ref/gait2392_thelen2003muscle.osim" -x "$X" -t $HS0:$HS1 -o "$O/gait2392_cycle_perkg.tsv" "$IK"
"$B/invdyn" -q -n -X knee_angle_r,knee_angle_l -x "$X" -t $HS0:$HS1 -o "$O/default_cycle_perkg.tsv" "$IK"
col() { awk -F'\t' -v n="$2" '/^##/ { next } /^#/ { sub(/^# ?/, ""); for (i = 1; i <= NF; i++) { h = $i; sub(/\[.*$/, "", h); if (h == n) c = i }; next } c { print $c }' "$1"; }
ext() { col "$1" "$2" | sort -g | sed -n "$3"; }
echo
echo "peak moments [N*m/kg] and powers [W/kg], right gait cycle $HS0-$HS1 s (gait2392 signs: knee + = extension;"
echo "default model: knee + = flexion); Winter (2009) normal cadence, approximate ranges of the published curves' peaks:"
printf '  %-26s %9s %9s   %s\n' "" gait2392 default Winter
G=$O/gait2392_cycle_perkg.tsv; D=$O/default_cycle_perkg.tsv
printf '  %-26s %9.3f %9.3f   %s\n' "hip extensor moment" "$(ext $G hip_flexion_r_moment 1p | tr -d -)" "$(ext $D hip_flexion_r_moment 1p | tr -d -)" "0.6-1.0"
printf '  %-26s %9.3f %9.3f   %s\n' "hip flexor moment" "$(ext $G hip_flexion_r_moment '$p')" "$(ext $D hip_flexion_r_moment '$p')" "0.5-0.8"
printf '  %-26s %9.3f %9.3f   %s\n' "knee extensor moment" "$(ext $G knee_angle_r_moment '$p')" "$(ext $D knee_angle_r_moment 1p | tr -d -)" "0.4-0.8"
printf '  %-26s %9.3f %9.3f   %s\n' "ankle plantarflexor moment" "$(ext $G ankle_angle_r_moment 1p | tr -d -)" "$(ext $D ankle_angle_r_moment 1p | tr -d -)" "1.4-1.7"
printf '  %-26s %9.3f %9.3f   %s\n' "ankle power generation" "$(ext $G ankle_angle_r_power '$p')" "$(ext $D ankle_angle_r_power '$p')" "2.5-4"
printf '  %-26s %9.3f %9.3f   %s\n' "knee power absorption" "$(ext $G knee_angle_r_power 1p | tr -d -)" "$(ext $D knee_angle_r_power 1p | tr -d -)" "0.5-1.5"
echo "  (Winter's ranges are approximate, as commonly quoted from his normal-cadence curves;"
echo "   OpenSim's own ID result for this trial is not in ../shared, so no direct comparison)"
echo
echo "actuator sizing, normal gait (subject01, default model, ground reactions), right cycle, 30 % assistance, 75 kg:"
"$B/invdyn" -q -S -a 0.3 -B 75 -X knee_angle_r,knee_angle_l -x "$X" -t $HS0:$HS1 -O "$O/sizing_normal_op.tsv" "$IK" > "$O/sizing_normal.tsv"
show() { awk -F'\t' '/^##/ { next } /^#/ { next } $1 ~ /_r$/ && $1 !~ /subtalar|mtp/ {
	printf "  %-16s %8.2f %8.2f %8.1f %8.1f %8.1f %8.2f %8.2f\n", $1, $2, $3, $4, $5, $6, $7, $8 }' "$1"; }
hdr() { printf '  %-16s %8s %8s %8s %8s %8s %8s %8s\n' coordinate "Tpk[Nm]" "Trms" "P+pk[W]" "P-pk" "w[deg/s]" "W+[J]" "W-[J]"; }
hdr; show "$O/sizing_normal.tsv"
echo
echo "open chain (pelvis fixed, no ground reactions: the PwMS cycle has none), one cycle of 1.234 s,"
echo "share/data/gait_normal.tsv vs gait_ms.tsv, 30 % assistance, 75 kg (swing-leg dynamics only: stance moments absent):"
for c in normal ms; do
	awk -F'\t' -v T=1.234 '/^##/ { print; next } /^#/ { sub(/cycle\[%\]/, "time[s]"); print; next } { $1 = $1 / 100 * T; print }' OFS='\t' "$S/data/gait_$c.tsv" > "$O/gait_$c.motion.tsv"
	"$B/invdyn" -q -W -S -a 0.3 -B 75 -p subtalar_angle_r=0,subtalar_angle_l=0,mtp_angle_r=0,mtp_angle_l=0 \
		-O "$O/sizing_${c}_open_op.tsv" "$O/gait_$c.motion.tsv" > "$O/sizing_${c}_open.tsv"
	echo "  $c:"; hdr; show "$O/sizing_${c}_open.tsv"
done
# ---- plots ----
if ! command -v gnuplot > /dev/null 2>&1; then echo "  (gnuplot not found: no plots)"; exit 0; fi
# % of the cycle, moments and powers of hip, knee (flexion +), ankle: default model
awk -F'\t' -v a=$HS0 -v b=$HS1 -v OFS='\t' '/^##/ { next } /^#/ { sub(/^# ?/, ""); for (i = 1; i <= NF; i++) { h = $i; sub(/\[.*$/, "", h); c[h] = i }; print "# cycle[%]\thip_moment\tknee_moment\tankle_moment\thip_power\tknee_power\tankle_power"; next }
	{ print 100 * ($1 - a) / (b - a), $c["hip_flexion_r_moment"], $c["knee_angle_r_moment"], $c["ankle_angle_r_moment"], $c["hip_flexion_r_power"], $c["knee_angle_r_power"], $c["ankle_angle_r_power"] }' "$D" > "$O/default_cycle_plot.tsv"
P=$O/sizing_normal_op.tsv
col "$P" hip_flexion_r.speed > "$O/.h1"; col "$P" hip_flexion_r.torque > "$O/.h2"
col "$P" knee_angle_r.speed > "$O/.k1"; col "$P" knee_angle_r.torque > "$O/.k2"
col "$P" ankle_angle_r.speed > "$O/.a1"; col "$P" ankle_angle_r.torque > "$O/.a2"
{ echo "# hip.speed[deg/s]	hip.torque[N*m]	knee.speed[deg/s]	knee.torque[N*m]	ankle.speed[deg/s]	ankle.torque[N*m]"
  paste "$O/.h1" "$O/.h2" "$O/.k1" "$O/.k2" "$O/.a1" "$O/.a2"; } > "$O/sizing_normal_op_plot.tsv" 2> /dev/null || true
for fmt in png svg; do
	gnuplot -e "data='$O/default_cycle_plot.tsv'; out='$O/moments_powers.$fmt'; fmt='$fmt'" mk/plots/invdyn.gp
	gnuplot -e "n='$O/sizing_normal_op_plot.tsv'; out='$O/sizing_torque_speed.$fmt'; fmt='$fmt'" mk/plots/invdyn_sizing.gp
done
rm -f "$O"/.h1 "$O"/.h2 "$O"/.k1 "$O"/.k2 "$O"/.a1 "$O"/.a2
echo "  plots: $O/moments_powers.png|svg, $O/sizing_torque_speed.png|svg"
