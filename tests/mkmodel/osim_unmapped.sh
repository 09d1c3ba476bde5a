# SPDX-License-Identifier: BSD-2-Clause
# mkmodel -i lists on stderr, by kind and count, everything it does not map
# (a silent drop is a defect): a small .osim generated from
# tests/data/osim/leg4x.osim with one element of each kind the importer
# leaves out (marker, actuator, controller, probe, contact geometry, a
# constraint class it ignores, a force class it does not know, a muscle
# element it does not know; the muscle's own ActiveForceLengthCurve is
# mapped now and so not listed), then each shipped reference model in
# ../shared/reference/opensim (skipped without ../shared): their muscle
# classes' curves are imported (lib/muscle.c), what is left is listed.
. "$TESTDIR/../lib.sh"
src="$TESTDIR/../data/osim/leg4x.osim"
[ -f "$src" ] || die "no $src"
list() { sed -n "s|^mkmodel: $1: not mapped: ||p" err.txt; }

awk '
/<\/ConstraintSet>/ { sub(/<groups \/>/, "") }
/<CoordinateCouplerConstraint name="pf_con">/ {
	print "<WeldConstraint name=\"weld\"><isEnforced>true</isEnforced></WeldConstraint>" }
/<Millard2012EquilibriumMuscle name="recfem_r">/ { print; print "<ActiveForceLengthCurve name=\"afl\"><min_norm_active_fiber_length>0.47</min_norm_active_fiber_length></ActiveForceLengthCurve><fiber_force_length_curve_x>1</fiber_force_length_curve_x>"; next }
/<ContactHalfSpace name="floor">/ { print "<ContactSphere name=\"heel\"><radius>0.03</radius></ContactSphere>" }
/<\/Model>/ {
	print "<ControllerSet name=\"controllerset\"><objects><PrescribedController name=\"pc\"/></objects><groups /></ControllerSet>"
	print "<ProbeSet name=\"probeset\"><objects><Umberger2010MuscleMetabolicsProbe name=\"met\"/><JointInternalPowerProbe name=\"jp\"/></objects><groups /></ProbeSet>"
}
{ print }' "$src" > kinds.osim
grep -q '<ProbeSet' kinds.osim && grep -q WeldConstraint kinds.osim && grep -q ContactSphere kinds.osim || die "kinds.osim not generated"
mkmodel -i kinds.osim -o kinds.msk 2> err.txt || die "kinds.osim: $(cat err.txt)"
[ -s kinds.msk ] || die "no model written"
got=$(list kinds.osim)
want="1 WeldConstraint, 1 Millard2012EquilibriumMuscle/fiber_force_length_curve_x, 1 CoordinateActuator, 1 ExpressionBasedCoordinateForce, 1 ContactSphere, 1 ContactHalfSpace, 1 PrescribedController, 1 Umberger2010MuscleMetabolicsProbe, 1 JointInternalPowerProbe"
[ "$got" = "$want" ] || die "kinds.osim not-mapped list:
got:  $got
want: $want"
pass "one element of each unmapped kind listed with its count"
# the unmodified file: only what it has
mkmodel -i "$src" -o leg.msk 2> err.txt || die "leg4x: $(cat err.txt)"
got=$(sed -n 's|^mkmodel: .*leg4x.osim: not mapped: ||p' err.txt)
[ "$got" = "1 CoordinateActuator, 1 ExpressionBasedCoordinateForce, 1 ContactHalfSpace" ] || die "leg4x list: $got"
pass "leg4x.osim: its four unmapped elements"

ref=$SHARED/reference/opensim
[ -d "$ref" ] || skip "no ../shared/reference/opensim"
check() {  # file, expected list
	mkmodel -i "$ref/$1" -o ref.msk 2> err.txt || die "$1: $(cat err.txt)"
	got=$(sed -n "s|^mkmodel: .*/$1: not mapped: ||p" err.txt)
	[ "$got" = "$2" ] || die "$1 not-mapped list:
got:  $got
want: $2"
	pass "$1: $(echo "$2" | tr ',' '\n' | grep -c .) kinds listed"
}
S=Schutte1993Muscle T=Thelen2003Muscle M=Millard2012EquilibriumMuscle
check Arnold2010_pelvisFixed.osim ""
check Rajagopal2016.osim "17 CoordinateActuator"
check gait2392_thelen2003muscle.osim ""
# and each muscle carries its class's curves in the model written
mkmodel -i "$ref/Arnold2010_pelvisFixed.osim" -o arnold.msk 2> err.txt || die "arnold: $(cat err.txt)"
n=$(grep -c '^curves [^ ]* schutte ' arnold.msk); [ "$n" = 90 ] || die "arnold: $n Schutte curve sets, want 90"
n=$(grep -c '^curve [^ ]* f[lpt]e* ' arnold.msk); [ "$n" = 270 ] || die "arnold: $n Schutte splines, want 270 (fl, fpe, ft)"
n=$(grep -c '^curves [^ ]* thelen ' arnold.msk); [ "$n" = 6 ] || die "arnold: $n Thelen sets, want 6"
pass "Arnold: 90 Schutte muscles x 3 splines, 6 Thelen muscles in the .msk"
n=$(grep -c '^vmax0 [^ ]* 5$' arnold.msk); [ "$n" = 6 ] || die "arnold: $n vmax0 records (the file's Vmax0 = 5 on its 6 Thelen2003Muscles), want 6"
pass "Arnold: the 6 Thelen2003Muscles' Vmax0 = 5 lopt/s in the .msk"
# Rajagopal's ignore_tendon_compliance: a rigid tendon on exactly the muscles the file says true
mkmodel -i "$ref/Rajagopal2016.osim" -o raj.msk 2> err.txt || die "rajagopal: $(cat err.txt)"
want=$(grep -c '<ignore_tendon_compliance>true' "$ref/Rajagopal2016.osim")
n=$(grep -c '^tendon [^ ]* rigid$' raj.msk); [ "$n" = "$want" ] && [ "$n" -gt 0 ] || die "rajagopal: $n rigid tendons, the file has $want"
grep -q '^tendon addbrev_r rigid$' raj.msk && ! grep -q '^tendon soleus_r ' raj.msk || die "rajagopal: addbrev_r (true) rigid, soleus_r (false) elastic"
pass "Rajagopal: $n rigid tendons (ignore_tendon_compliance true), the other muscles elastic"
