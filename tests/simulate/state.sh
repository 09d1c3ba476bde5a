# SPDX-License-Identifier: BSD-2-Clause
# simulate: initial speeds (-w) and locked coordinates (-K), the options that
# let a run start from a fitted state (gaitfit) with the same coordinates held.
. "$TESTDIR/../lib.sh"
printf '# time[s]\tpsoas_r.excitation\tiliacus_r.excitation\n0\t1\t1\n0.2\t1\t1\n' > exc.tsv
printf '# time[s]\tpsoas_r.excitation\n0\t0\n0.01\t0\n' > zero.tsv
# -K: the hip flexors at full excitation move the knee in a free run; locked at
# its -p value it stays exactly there (column shown, speed and accel 0)
simulate -z -d 0.05 -p knee_angle_r=30 -s time,knee_angle_r < exc.tsv > free.tsv || die "free run"
simulate -z -d 0.05 -p knee_angle_r=30 -K knee_angle_r -s time,knee_angle_r,hip_flexion_r[ < exc.tsv > lock.tsv 2> err.txt || die "-K: $(cat err.txt)"
awk -v x="$(col free.tsv knee_angle_r | tail -1)" 'BEGIN { exit !(x < 29 || x > 31) }' || die "the free knee should move: $(col free.tsv knee_angle_r | tail -1)"
[ "$(col lock.tsv knee_angle_r | sort -u)" = "30" ] || die "-K knee_angle_r: $(col lock.tsv knee_angle_r | tr '\n' ' ')"
[ "$(col lock.tsv knee_angle_r.speed | sort -u)" = "0" ] && [ "$(col lock.tsv knee_angle_r.accel | sort -u)" = "0" ] || die "-K: speed/accel not 0"
pass "-K knee_angle_r holds the knee at exactly 30 deg over 0.2 s (free: $(col free.tsv knee_angle_r | tail -1) deg)"
awk -v x="$(col lock.tsv hip_flexion_r | tail -1)" 'BEGIN { exit !(x > 5) }' || die "-K: the hip should still flex"
pass "-K: the free hip still flexes ($(col lock.tsv hip_flexion_r | tail -1) deg)"
grep -q '^## simulate .* -p knee_angle_r=30 -K knee_angle_r:' lock.tsv || die "-K not in the provenance line: $(grep '^##' lock.tsv)"
pass "-p and -K in the provenance line"
# -w: the ankle as a passive pendulum (every other coordinate locked, passive
# moments and damping off).  ODE's step is symplectic Euler: qd1 = qd0 + h a0,
# q1 = q0 + h qd1, a0 independent of qd0 at t = 0 (the forces of the initial
# state), so an initial speed w adds exactly w to qd1 and h w to q1
K=hip_flexion_r,hip_adduction_r,hip_rotation_r,knee_angle_r,subtalar_angle_r,mtp_angle_r
simulate -z -P -j 0 -d 0.001 -t 0.001 -K $K -s time,ankle_angle_r < zero.tsv > w0.tsv || die "-K ankle only"
simulate -z -P -j 0 -d 0.001 -t 0.001 -K $K -w ankle_angle_r=-50 -s time,ankle_angle_r < zero.tsv > w1.tsv || die "-w"
near "$(col w1.tsv ankle_angle_r.speed | head -1)" -50 0 "-w ankle_angle_r=-50: first row's speed (deg/s)"
near "$(col w1.tsv ankle_angle_r | head -1)" 0 0 "-w: first row's angle unchanged (deg)"
s0=$(col w0.tsv ankle_angle_r.speed | tail -1); s1=$(col w1.tsv ankle_angle_r.speed | tail -1)
q0=$(col w0.tsv ankle_angle_r | tail -1); q1=$(col w1.tsv ankle_angle_r | tail -1)
near "$(awk -v a="$s1" -v b="$s0" 'BEGIN { printf "%.12g", a - b }')" -50 1e-6 "-w: speed after one 1 ms step = speed without -w + w (deg/s)"
near "$(awk -v a="$q1" -v b="$q0" 'BEGIN { printf "%.12g", a - b }')" -0.05 1e-6 "-w: angle after one step = angle without -w + h w (deg)"
near "$q1" "$(awk -v v="$s1" 'BEGIN { printf "%.12g", 0.001 * v }')" 1e-6 "-w: q1 = q0 + h qd1 (symplectic Euler, deg)"
# bad usage and bad data
expect_fail 2 "-w: expected COORD=VALUE, found 'knee_angle_r'" simulate -z -w knee_angle_r < zero.tsv
expect_fail 2 "-w: bad number 'x' for knee_angle_r" simulate -z -w knee_angle_r=x < zero.tsv
expect_fail 1 "-w: unknown coordinate 'kne'" simulate -z -w kne=1 < zero.tsv
expect_fail 1 "-w: knee_angle_r is not a free coordinate" simulate -z -K knee_angle_r -w knee_angle_r=10 < zero.tsv
expect_fail 1 "-K: unknown coordinate 'foo' in model default" simulate -z -K foo < zero.tsv
expect_fail 1 "-K: patellofemoral_r_tx is not a free coordinate (it follows knee_angle_r)" simulate -z -K patellofemoral_r_tx < zero.tsv
expect_fail 1 "joint hip_r: 2 free coordinates: not supported" simulate -z -K hip_adduction_r < zero.tsv
echo "1..$N_OK"
