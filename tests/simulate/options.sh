# SPDX-License-Identifier: BSD-2-Clause
# simulate: passive joint moments (-P, -j), exact paths (-x), the fast mode
# (-f), LCM input (-l), wall-clock pacing (-R) and the free pelvis (-F)
# against independent numbers.
. "$TESTDIR/../lib.sh"
printf '# time[s]\tpsoas_r.excitation\tiliacus_r.excitation\n0\t1\t1\n0.2\t1\t1\n' > exc.tsv
# -x: exact paths every step; the default holds wrap tangent points within
# 0.5 deg of motion (second-order length error): the runs agree closely
simulate -z -d 0.1 -s time,hip_flexion_r[ < exc.tsv > held.tsv || die "held"
simulate -z -x -d 0.1 -s time,hip_flexion_r[ < exc.tsv > exact.tsv || die "-x"
near "$(col held.tsv hip_flexion_r | tail -1)" "$(col exact.tsv hip_flexion_r | tail -1)" 0.05 "hip flexion at 0.2 s, held vs exact paths (deg)"
# -f: fitted paths as joint torques at 2.5 ms follow the default mode (test_sim
# bounds the two within 1.2 deg over 1 s; here 0.2 s of hip flexion)
simulate -z -f -d 0.1 -s time,hip_flexion_r[ < exc.tsv > fast.tsv || die "-f"
near "$(col fast.tsv hip_flexion_r | tail -1)" "$(col held.tsv hip_flexion_r | tail -1)" 0.5 "-f: hip flexion at 0.2 s vs the default mode (deg)"
grep -q '^## simulate .* -k 0.004 .* -f: .*fitted' fast.tsv || die "-f: provenance line: $(grep '^##' fast.tsv)"
pass "-f: step 2.5 ms and the fitted paths noted in the provenance line"
expect_fail 2 "-f and -x exclude each other" simulate -z -f -x < exc.tsv
# -P / -j change the dynamics (passive moments and damping off / heavier)
simulate -z -P -d 0.1 -s time,hip_flexion_r[ < exc.tsv > nop.tsv || die "-P"
simulate -z -j 5 -d 0.1 -s time,hip_flexion_r[ < exc.tsv > damp.tsv || die "-j"
a=$(col held.tsv hip_flexion_r | tail -1); b=$(col damp.tsv hip_flexion_r | tail -1)
awk -v a="$a" -v b="$b" 'BEGIN { exit !(b < a - 0.5) }' || die "-j 5 should slow the hip: $b vs $a deg"
pass "-j 5 N m s/rad slows hip flexion ($b vs $a deg at 0.2 s)"
grep -q 'passive joint moments off' nop.tsv || die "-P not in the provenance line"
pass "-P noted in the provenance line"
expect_fail 2 "-j: damping must be >= 0" simulate -z -j -1 < exc.tsv
# -F: the dropped model falls with g: with its joints locked (-K) the pelvis
# drops g t^2/2 exactly (the leapfrog start covers the free root: 1e-9 m);
# with free joints the muscles' passive forces pull the pelvis relative to
# the legs (0.439 mm instead of 0.490 after 10 ms)
printf '# time[s]\tpsoas_r.excitation\n0\t0\n0.01\t0\n' > zero.tsv
lock=$(awk -F'\t' '!/^#/ && $10 == "-" && $1 !~ /^lumbar/ { print $1 }' "$MSK_SHAREDIR/models/default/coords.tsv" | sed 's/_r$//' | awk '{ print $0 "_r," $0 "_l" }' | paste -sd, -)
simulate -z -F -K "$lock" -d 0.01 -s time,pelvis_ty < zero.tsv > fall.tsv || die "-F"
y0=$(col fall.tsv pelvis_ty | head -1); y1=$(col fall.tsv pelvis_ty | tail -1)
near "$(awk -v a="$y0" -v b="$y1" 'BEGIN { print a - b }')" "$(awk 'BEGIN { print 9.80665 * 0.01 * 0.01 / 2 }')" 1e-9 "-F -K: pelvis drop after 10 ms vs g t^2/2 (m)"
# -R: a 0.3 s run paced to the wall clock takes at least 0.3 s (and not 10x more)
printf '# time[s]\tpsoas_r.excitation\n0\t0\n0.3\t0\n' > z3.tsv
t0=$(date +%s.%N); simulate -z -R -d 0.01 -s time < z3.tsv > /dev/null || die "-R"; t1=$(date +%s.%N)
awk -v a="$t0" -v b="$t1" 'BEGIN { d = b - a; exit !(d >= 0.3 && d < 3) }' || die "-R: 0.3 s run took $(awk -v a="$t0" -v b="$t1" 'BEGIN { print b - a }') s"
pass "-R paces a 0.3 s run to the wall clock"
# -l: excitations from an LCM log written by fesgen give the same run as the table
fesgen -g hip-flexion -t 0.05 -L "file://$PWD/x.lcm?mode=w" > /dev/null || die "fesgen -L"
simulate -l "file://$PWD/x.lcm?speed=0" -d 0.01 -s time,hip_flexion_r[ > lcm.tsv 2> err.txt || die "-l: $(cat err.txt)"
fesgen -g hip-flexion -t 0.05 | simulate -d 0.01 -s time,hip_flexion_r[ > tab.tsv || die "table run"
[ "$(grep -vc '^#' lcm.tsv)" -eq 6 ] || die "-l rows: $(grep -vc '^#' lcm.tsv)"
near "$(col lcm.tsv hip_flexion_r | tail -1)" "$(col tab.tsv hip_flexion_r | tail -1)" 1e-9 "-l LCM log run = table run at 0.05 s (deg)"
echo "1..$N_OK"
