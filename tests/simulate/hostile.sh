# SPDX-License-Identifier: BSD-2-Clause
# simulate: absurd numbers and models that reached ODE's abort() or ran
# without end (issue 13, items 3 and 4); every input is made here.
. "$TESTDIR/../lib.sh"
T="timeout 60"
printf '# time[s]\tpsoas_r.excitation\n0\t1\n0.02\t1\n' > ok.tsv
# initial speeds beyond the simulation's speed limit (ODE aborted at 1e308)
expect_fail 1 "coordinate hip_flexion_r: initial speed 1e+308 deg/s is beyond the simulation's speed limit of +-11459.2 deg/s" $T simulate -z -w hip_flexion_r=1e308 ok.tsv
expect_fail 1 "coordinate knee_angle_r: initial speed -2000000 deg/s is beyond" $T simulate -z -f -d 0.02 -w knee_angle_r=-2e6 ok.tsv
# input times that end nothing: inf, and 1e308 (more steps than a run takes)
printf '# time[s]\tpsoas_r.excitation\n0\t1\ninf\t1\n' > tinf.tsv
expect_fail 1 "tinf.tsv:3:1: column 'time': time inf s is more than 1000000000000 steps of 0.001 s after the first row (0 s)" $T simulate -z tinf.tsv
printf '# time[s]\tpsoas_r.excitation\n0\t1\n0.01\t1\n1e308\t0\n' > tbig.tsv
expect_fail 1 "tbig.tsv:4:1: column 'time': time 1e+308 s is more than 1000000000000 steps" $T simulate -z tbig.tsv
# counts from option values: -t 1e17 (a float->long overflow), -d 1e10 (an int overflow)
expect_fail 2 "-t 1e+17: more than 1000000000000 steps of 0.001 s" $T simulate -z -t 1e17 ok.tsv
expect_fail 2 "-t: bad time 'inf'" $T simulate -z -t inf ok.tsv
expect_fail 2 "-d 1e+10: more than 1000000000000 steps of 0.001 s between output rows" $T simulate -z -d 1e10 ok.tsv
printf '# time[s]\tpsoas_r.excitation\n5\t1\n5.02\t1\n' > late.tsv
expect_fail 1 "-t 1 is before the input's first time 5 s" $T simulate -z -t 1 late.tsv
# a bound that is not hit still runs: -t within the input, -d a large multiple
$T simulate -z -t 0.02 -d 0.02 -s time ok.tsv > run.tsv || die "-t 0.02 -d 0.02 failed"
[ "$(grep -vc '^#' run.tsv)" -eq 2 ] || die "-t 0.02 -d 0.02: want rows at 0 and 0.02: $(cat run.tsv)"
pass "-t 0.02 -d 0.02: rows at 0 and 0.02"
# models edited from the compiled default one that reached ODE's abort()
# (exit 134, nothing printed): gravity 1e308, a body of 1e308 kg, an axis
# function of scale 0.  Each must end in exit 1 with a message.
D="$MSK_SHAREDIR/models/default.msk"
[ -r "$D" ] || die "no compiled default model $D"
awk '$1 == "gravity" { $3 = "1e308" } { print }' "$D" > grav.msk
awk '$1 == "body" && $2 == "femur_r" { $3 = "1e308" } { print }' "$D" > mass.msk
awk '$1 == "axis" && $6 == "ankle_angle_r" && $7 == "linear" && !done { $8 = "0"; done = 1 } { print }' "$D" > scale0.msk
cmp -s grav.msk "$D" && die "gravity edit did not apply"
cmp -s mass.msk "$D" && die "mass edit did not apply"
cmp -s scale0.msk "$D" && die "axis edit did not apply"
expect_fail 1 "gravity" $T simulate -m ./grav.msk -z ok.tsv
expect_fail 1 "mass" $T simulate -m ./mass.msk -z ok.tsv
expect_fail 1 "ODE\|axis\|scale" $T simulate -m ./scale0.msk -z ok.tsv
expect_fail 1 "gravity" $T simulate -f -d 0.02 -m ./grav.msk -z ok.tsv
