# SPDX-License-Identifier: BSD-2-Clause
# External joint torques: <coord>.torque[N*m] input columns, the actuator
# bounds (-U), the applied torque and power columns, torques from an LCM log
# (-E file://), and their errors.
. "$TESTDIR/../lib.sh"
share="$MSK_SHAREDIR/models/default"
lock=$(awk -F'\t' '!/^#/ && $10 == "-" && $1 !~ /^lumbar/ { print $1 }' "$share/coords.tsv" | sed 's/_r$//' | awk '{ print $0 "_r," $0 "_l" }' | paste -sd, - | sed 's/knee_angle_r,//')
# the hanging right knee at 30 deg, every muscle off: a constant 12 N m flexing torque
printf '# time[s]\tknee_angle_r.torque[N*m]\n0\t12\n0.1\t12\n' > tau.tsv
simulate -z -p knee_angle_r=30 -K "$lock" -t 0.1 -d 0.01 -s knee_angle_r tau.tsv > run.tsv || die "torque run"
t=$(col run.tsv knee_angle_r.torque | tail -1)
near "$t" 12 1e-12 "applied torque column (N m)"
p=$(col run.tsv knee_angle_r.power | tail -1); w=$(col run.tsv knee_angle_r.speed | tail -1)
near "$p" "$(awk -v w="$w" 'BEGIN { print 12 * w * 3.14159265358979 / 180 }')" 1e-6 "power = torque x speed (W)"
q1=$(col run.tsv knee_angle_r | tail -1)
printf '# time[s]\tpsoas_r.excitation\n0\t0\n0.1\t0\n' > zero.tsv
simulate -z -p knee_angle_r=30 -K "$lock" -t 0.1 -d 0.01 -s knee_angle_r zero.tsv > free.tsv || die "no-torque run"
q0=$(col free.tsv knee_angle_r | tail -1)
awk -v a="$q1" -v b="$q0" 'BEGIN { exit !(a > b + 1) }' || die "12 N m flexing torque did not flex the knee ($q1 vs $q0)"
pass "a flexing torque flexes the knee ($q1 vs $q0 deg at 0.1 s)"
# -U: the torque bound clips the command
simulate -z -p knee_angle_r=30 -K "$lock" -t 0.05 -d 0.01 -U 5 -s knee_angle_r.torque tau.tsv > clip.tsv || die "-U"
near "$(col clip.tsv knee_angle_r.torque | tail -1)" 5 1e-12 "-U 5: 12 N m clipped to 5"
grep -q -- '-U 5' clip.tsv || die "-U not in the provenance"; pass "-U in the provenance line"
# -U with a power bound: |tau w| <= P
simulate -z -p knee_angle_r=30 -K "$lock" -t 0.1 -d 0.01 -U 50:0:0.5 -s knee_angle_r tau.tsv > pw.tsv || die "-U power"
pmax=$(col pw.tsv knee_angle_r.torque | tail -1); wv=$(col pw.tsv knee_angle_r.speed | tail -1)
awk -v t="$pmax" -v w="$wv" 'BEGIN { p = t * w * 3.14159265358979 / 180; if (p < 0) p = -p; exit !(p <= 0.5 + 1e-9) }' || die "power bound broken: $pmax N m at $wv deg/s"
pass "-U 50:0:0.5: power within 0.5 W ($pmax N m at $wv deg/s)"
# -E: the same torque from an LCM log (file://) gives the same run
if [ -n "${MSK_UNIT:-}" ] && [ -x "$MSK_UNIT/test_exo" ]; then
	"$MSK_UNIT/test_exo" log "$PWD/tau.lcm" || die "writing the log"
	simulate -z -p knee_angle_r=30 -K "$lock" -t 0.1 -d 0.01 -s knee_angle_r -E "file://$PWD/tau.lcm?speed=0" zero.tsv > lcm.tsv || die "-E"
	near "$(col lcm.tsv knee_angle_r | tail -1)" "$q1" 1e-9 "-E file:// log = the table's torque column (deg at 0.1 s)"
	near "$(col lcm.tsv knee_angle_r.torque | tail -1)" 12 1e-12 "-E: applied torque"
	# the log ends at 0.1 s: a longer -t is an error
	printf '# time[s]\tpsoas_r.excitation\n0\t0\n1\t0\n' > zero1.tsv
	expect_fail 1 "LCM torque input (-E) stopped at t = 0.1 s" simulate -z -p knee_angle_r=30 -K "$lock" -t 0.2 -E "file://$PWD/tau.lcm?speed=0" -o never.tsv zero1.tsv
	[ ! -e never.tsv ] || die "output left behind"; pass "no output file"
fi
# errors
printf '# time[s]\tknee_angle_x.torque[N*m]\n0\t1\n0.1\t1\n' > bad.tsv
expect_fail 1 "bad.tsv:.*column 'knee_angle_x.torque': no coordinate 'knee_angle_x'" simulate -z bad.tsv
printf '# time[s]\tknee_angle_r.torque[N]\n0\t1\n0.1\t1\n' > bad.tsv
expect_fail 1 "unit 'N' (want N\*m)" simulate -z bad.tsv
printf '# time[s]\tankle_angle_r.torque[N*m]\n0\t1\n0.1\t1\n' > bad.tsv
expect_fail 1 "coordinate ankle_angle_r cannot take a joint torque" simulate -z -K ankle_angle_r bad.tsv
printf '# time[s]\tknee_angle_r.torque[N*m]\n0\t1\n0.1\tNaN\n' > bad.tsv
expect_fail 1 "bad.tsv:3:2: column 'knee_angle_r.torque': NaN" simulate -z bad.tsv
expect_fail 2 "-U: want TMAX" simulate -z -U -1 tau.tsv
expect_fail 2 "-U: want TMAX" simulate -z -U 5:x tau.tsv
exit 0
