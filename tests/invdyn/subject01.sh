# SPDX-License-Identifier: BSD-2-Clause
# subject01.sh -- invdyn on OpenSim's tutorial trial subject01 walk1 (IK,
# ground reactions and ExternalLoads from ../shared; skipped without them):
# imported gait2392 with OpenSim's own ID set-up (0.4-1.6 s, 6 Hz) and the
# default model (knee sign flipped).  OpenSim's own ID result for this trial
# is not in ../shared, so the checks are: residual forces (RMS) within the
# 5 % of the peak external force of the usual guideline (Hicks et al. 2015),
# peak moments per kg over the right gait cycle inside physiological bands
# around Winter's normative values, and the ankle moment (set by the
# ground reaction's lever arm) the same on both models within 5 %.
. "$TESTDIR/../lib.sh"
R=$SHARED/reference/opensim
[ -f "$R/subject01_walk1_ik.mot" ] && [ -f "$R/gait2392_pipeline/subject01_walk1_grf.xml" ] || skip "no ../shared/reference/opensim"
X=$R/gait2392_pipeline/subject01_walk1_grf.xml
invdyn -m "$R/gait2392_thelen2003muscle.osim" -x "$X" -t 0.4:1.6 "$R/subject01_walk1_ik.mot" > g.tsv 2> g.err || die "gait2392: $(cat g.err)"
cat g.err
for a in tx ty tz; do
	p=$(sed -n "s/.*residual pelvis_${a}_force: .*(RMS \([0-9.e+-]*\) % of the peak.*/\1/p" g.err)
	[ -n "$p" ] || die "no residual pelvis_${a}_force on stderr"
	awk -v p="$p" 'BEGIN { exit !(p < 5) }' || die "gait2392: residual pelvis_${a}_force RMS $p % of the peak external force (> 5 %)"
	pass "gait2392: residual pelvis_${a}_force RMS $p % of the peak external force (< 5 %)"
done
# the right gait cycle (heel strikes 0.6182, 1.8522 s), per kg
invdyn -q -n -m "$R/gait2392_thelen2003muscle.osim" -x "$X" -t 0.6182:1.8522 "$R/subject01_walk1_ik.mot" > gk.tsv || die "gait2392 -n"
invdyn -q -n -X knee_angle_r,knee_angle_l -x "$X" -t 0.6182:1.8522 "$R/subject01_walk1_ik.mot" > dk.tsv || die "default -n"
mn() { col "$1" "$2" | sort -g | head -1; }
mx() { col "$1" "$2" | sort -g | tail -1; }
band() {  # value lo hi label
	awk -v v="$1" -v l="$2" -v h="$3" 'BEGIN { exit !(v >= l && v <= h) }' || die "$4: $1 outside $2..$3"
	pass "$4: $1 in $2..$3"
}
echo "# peak moments [N*m/kg] and powers [W/kg] over the right gait cycle; Winter (2009) normal cadence, approximate"
printf '#   %-28s %9s %9s %s\n' "" gait2392 default "Winter"
printf '#   %-28s %9.3f %9.3f %s\n' "hip extensor" "$(mn gk.tsv hip_flexion_r_moment | tr -d -)" "$(mn dk.tsv hip_flexion_r_moment | tr -d -)" "~0.6-1.0 (early stance)"
printf '#   %-28s %9.3f %9.3f %s\n' "hip flexor" "$(mx gk.tsv hip_flexion_r_moment)" "$(mx dk.tsv hip_flexion_r_moment)" "~0.5-0.8 (late stance)"
printf '#   %-28s %9.3f %9.3f %s\n' "knee extensor" "$(mx gk.tsv knee_angle_r_moment)" "$(mn dk.tsv knee_angle_r_moment | tr -d -)" "~0.4-0.8 (loading response)"
printf '#   %-28s %9.3f %9.3f %s\n' "ankle plantarflexor" "$(mn gk.tsv ankle_angle_r_moment | tr -d -)" "$(mn dk.tsv ankle_angle_r_moment | tr -d -)" "~1.4-1.7 (push-off)"
printf '#   %-28s %9.3f %9.3f %s\n' "ankle power generation" "$(mx gk.tsv ankle_angle_r_power)" "$(mx dk.tsv ankle_angle_r_power)" "~2.5-4 W/kg (push-off)"
band "$(mn gk.tsv ankle_angle_r_moment | tr -d -)" 1.2 2.0 "gait2392: peak ankle plantarflexor moment [N*m/kg]"
band "$(mn gk.tsv hip_flexion_r_moment | tr -d -)" 0.4 1.5 "gait2392: peak hip extensor moment [N*m/kg]"
band "$(mx gk.tsv knee_angle_r_moment)" 0.25 1.3 "gait2392: peak knee extensor moment [N*m/kg]"
band "$(mx gk.tsv ankle_angle_r_power)" 1.5 5 "gait2392: peak ankle power generation [W/kg]"
band "$(mn dk.tsv ankle_angle_r_moment | tr -d -)" 1.2 2.0 "default model: peak ankle plantarflexor moment [N*m/kg]"
a=$(mn gk.tsv ankle_angle_r_moment); b=$(mn dk.tsv ankle_angle_r_moment)
awk -v a="$a" -v b="$b" 'BEGIN { d = (a - b) / a; if (d < 0) d = -d; exit !(d < 0.05) }' || die "ankle: gait2392 $a vs default $b"
pass "peak ankle moment per kg: gait2392 $a, default $b (within 5 %)"
