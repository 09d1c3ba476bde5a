# SPDX-License-Identifier: BSD-2-Clause
# Ground contact (-G): the default model, joints locked (-K) at knees and
# ankles 22 deg, free pelvis (-F), dropped 1 cm onto a level floor: after
# 3 s the feet carry body weight within 0.5 %, the centre of pressure lies
# between them; OpenSim's external-load columns; scene and start errors.
. "$TESTDIR/../lib.sh"
contact_setup 3
pass "per-sphere columns with -s (lowest point $low m)"
printf "$hdr"'floor\t0\t%s\t0\t-\t-\t-\t0\t0\n' "$floor" > level.tsv
simulate -z -F -p $pose -K "$lock" -G level.tsv -t 3 -d 0.5 -s r_ground,l_ground zero.tsv > stand.tsv || die "standing run"
W=$(mkmodel -s default | awk -F'\t' '$1 == "## total_mass[kg]" { print $2 * 9.80665 }')
[ -n "$W" ] || W=$(awk 'BEGIN { print 67.927 * 9.80665 }')
fy=$(awk -F'\t' -v a="$(col stand.tsv r_ground_force_vy | tail -1)" -v b="$(col stand.tsv l_ground_force_vy | tail -1)" 'BEGIN { print a + b }')
near "$fy" "$W" "$(awk -v w="$W" 'BEGIN { print 0.005 * w }')" "standing after 3 s: vertical ground reaction = body weight (N)"
rz=$(col stand.tsv r_ground_force_pz | tail -1); lz=$(col stand.tsv l_ground_force_pz | tail -1)
awk -v r="$rz" -v l="$lz" 'BEGIN { exit !(r > 0.05 && l < -0.05 && (r + l) * (r + l) < 1e-6) }' || die "COP not between the feet: $rz $lz"
pass "centre of pressure between the feet (right z $rz, left z $lz)"
py=$(col stand.tsv r_ground_force_py | tail -1)
near "$py" "$floor" 1e-9 "the centre of pressure lies on the floor"
# OpenSim's external-load column convention in a .mot
simulate -z -F -p $pose -K "$lock" -G level.tsv -t 0.05 -s r_ground,l_ground -o grf.mot zero.tsv || die ".mot"
labels=$(awk '/^endheader/ { getline; print; exit }' grf.mot)
for c in r_ground_force_vx r_ground_force_vy r_ground_force_vz r_ground_force_px r_ground_force_py r_ground_force_pz \
         l_ground_force_vx l_ground_force_pz r_ground_torque_x r_ground_torque_y r_ground_torque_z l_ground_torque_y; do
	echo "$labels" | tr '\t' '\n' | grep -qx "$c" || die ".mot lacks $c"
done
pass ".mot has OpenSim's ground_force_v*/p*, ground_torque_* columns per foot (r_, l_)"
# errors: file:line, exit 1, no output file
printf "$hdr"'box\t1\t0.05\t0\t0.4\t0\t1\t0\t0\n' > bad.tsv
expect_fail 1 "bad.tsv:2:6: box size sy must be > 0" simulate -z -F -G bad.tsv -o never.tsv zero.tsv
[ ! -e never.tsv ] || die "output left behind"; pass "no output file"
printf "$hdr"'box\t1\t0.05\t0\t-0.4\t0.1\t1\t0\t0\n' > bad.tsv
expect_fail 1 "bad.tsv:2:5: box size sx must be > 0" simulate -z -F -G bad.tsv zero.tsv
printf "$hdr"'ramp\t1\t0.05\t0\t0.4\t0.1\t1\t0\t0\n' > bad.tsv
expect_fail 1 "bad.tsv:2:1: unknown kind 'ramp'" simulate -z -F -G bad.tsv zero.tsv
printf "$hdr"'floor\t0\t0.1\t0\t-\t-\t-\t0\t0\n' > high.tsv
expect_fail 1 "high.tsv: contact sphere s1_r (calcn_r) starts .* mm below the floor" simulate -z -F -G high.tsv -o never.tsv zero.tsv
[ ! -e never.tsv ] || die "output left behind"; pass "no output file"
printf "$hdr"'box\t0\t0\t0\t2\t0.3\t2\t0\t0\n' > inbox.tsv
expect_fail 1 "inbox.tsv:2: contact sphere .* inside box 1" simulate -z -F -p $pose -G inbox.tsv zero.tsv
expect_fail 1 "cannot open\|No such file" simulate -z -F -G nonexistent.tsv zero.tsv
# a model without contact spheres
cp -R "$share" m; rm m/contact.tsv
expect_fail 1 "-G: model .* has no contact spheres" simulate -m ./m -z -F -G level.tsv zero.tsv
exit 0
