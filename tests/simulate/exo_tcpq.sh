# SPDX-License-Identifier: BSD-2-Clause
# exo_tcpq.sh -- the exoskeleton loop between processes over LCM's TCP
# queue (tcpq://127.0.0.1:PORT): simulate publishes its state (-L) and
# takes joint torques (-E) in lockstep from a PD controller in another
# process (tests/simulate/tcpq.py pd), through the tcpq hub LCM's C library
# needs (tests/tcpq_hub.py: LCM ships one only in Java and .NET).  The plant is
# the hanging right knee alone (every other coordinate locked, the default
# model without muscles and ligaments, no passive moments or damping),
# started at 40 deg with the set point 30 deg, KP 100 N m/rad, KD 5 N m s/rad.
# The closed form it must follow, from invdyn on the same model: the
# holding moment tau_g(q) (the shank and foot's weight), the steady state
# KP (30 deg - q_ss) = tau_g(q_ss), and about it the second-order system
# J e'' + KD e' + (KP + tau_g'(q_ss)) e = 0, J the knee's generalised
# inertia: the steady-state error within 2 %, the 90-10 % rise time of the
# step within 10 % of that system's (the 2 ms zero-order hold and the
# linearisation over a 13 deg step are the differences).  Bounded: the
# hub and the controller end after 60 s at most, every wait is counted.
. "$TESTDIR/../lib.sh"
command -v python3 > /dev/null || skip "no python3 (the controller and the tcpq hub)"
PY="python3 $TESTDIR/tcpq.py"
KP=100 KD=5 QT=30 Q0=40 H=0.002 TEND=1.5
nomuscle_model nomus
LOCK=hip_flexion_r,hip_adduction_r,hip_rotation_r,ankle_angle_r,subtalar_angle_r,mtp_angle_r,hip_flexion_l,hip_adduction_l,hip_rotation_l,knee_angle_l,ankle_angle_l,subtalar_angle_l,mtp_angle_l
# invdyn of a knee motion q(t) = QQ + 0.5 A (t - 0.5)^2 (deg, deg/s^2), the
# rest of the model at 0: the knee moment at t = 0.5 s
knee_moment() {
	awk -v q="$1" -v a="$2" 'BEGIN { n = split("'"$LOCK"',knee_angle_r", c, ",")
		printf "# time[s]"; for (i = 1; i <= n; i++) printf "\t%s[deg]", c[i]; printf "\n"
		for (k = 0; k <= 100; k++) { t = k / 100; printf "%.10g", t
			for (i = 1; i <= n; i++) printf "\t%.12g", c[i] == "knee_angle_r" ? q + 0.5 * a * (t - 0.5) ^ 2 : 0
			printf "\n" } }' > km.tsv
	invdyn -m ./nomus -W -f -1 -q km.tsv > km.out || die "invdyn"
	col km.out knee_angle_r_moment | sed -n 51p
}
QS=$QT
for it in 1 2 3 4; do QS=$(awk -v t="$(knee_moment $QS 0)" -v qt=$QT -v kp=$KP 'BEGIN { printf "%.12g", qt - t / kp * 180 / 3.141592653589793 }'); done
TG=$(knee_moment $QS 0)
DTG=$(awk -v a="$(knee_moment $(awk -v q=$QS 'BEGIN { print q + 1 }') 0)" -v b="$(knee_moment $(awk -v q=$QS 'BEGIN { print q - 1 }') 0)" 'BEGIN { printf "%.12g", (a - b) / (2 * 3.141592653589793 / 180) }')
J=$(awk -v a="$(knee_moment $QS 57.29577951308232)" -v t="$TG" 'BEGIN { printf "%.12g", a - t }')
# the linear system's step response from e0 = Q0 - QS at rest: its 90-10 % rise time
read WN ZETA TR <<EOF2
$(awk -v kp=$KP -v kd=$KD -v d=$DTG -v J=$J 'BEGIN { K = kp + d; wn = sqrt(K / J); z = kd / (2 * sqrt(K * J)); wd = wn * sqrt(1 - z * z)
	for (t = 0; t < 2; t += 1e-5) { e = exp(-z * wn * t) * (cos(wd * t) + z / sqrt(1 - z * z) * sin(wd * t))
		if (!t9 && e <= 0.9) t9 = t; if (!t1 && e <= 0.1) { t1 = t; break } }
	printf "%.6g %.6g %.6g\n", wn, z, t1 - t9 }')
EOF2
echo "## closed form: q_ss $QS deg (tau_g $TG N m, dtau_g/dq $DTG N m/rad), J $J kg m^2, wn $WN rad/s, zeta $ZETA, rise time $TR s"
# the three processes
printf '# time[s]\n0\n%s\n' $TEND > zero.tsv
python3 "$TESTDIR/../tcpq_hub.py" -n 3 port.txt 60 & RELAY=$!
for i in $(seq 100); do [ -s port.txt ] && break; sleep 0.1; done
[ -s port.txt ] || { kill $RELAY; die "the tcpq hub did not start"; }
URL=tcpq://127.0.0.1:$(cat port.txt)
$PY pd "$(cat port.txt)" $KP $KD $QT knee_angle_r ready 60 2> pd.err & PD=$!
for i in $(seq 100); do [ -f ready ] && break; sleep 0.1; done
[ -f ready ] || { kill $RELAY $PD; die "the controller did not subscribe"; }
simulate -m ./nomus -P -j 0 -T -k $H -d $H -t $TEND -p knee_angle_r=$Q0 -K "$LOCK" -L "$URL" -E "$URL" \
	-s time,knee_angle_r -q zero.tsv > run.tsv 2> run.err
rc=$?
wait $PD; wait $RELAY
[ $rc -eq 0 ] || die "simulate in the loop: $(cat run.err)"
N=$(sed -n 's/.*answered \([0-9]*\) states.*/\1/p' pd.err)
[ "$N" = "$(awk -v t=$TEND -v h=$H 'BEGIN { printf "%d", t / h + 1.5 }')" ] || die "the controller answered $N states: $(cat pd.err)"
pass "closed loop across three processes over $URL: $N states and commands, one per step"
# steady state: the mean error over the last 0.2 s
ESS=$(col run.tsv knee_angle_r | awk -v n=$(col run.tsv knee_angle_r | wc -l) -v qt=$QT -v h=$H 'NR > n - 0.2 / h { s += qt - $1; k++ } END { printf "%.6g", s / k }')
near "$ESS" "$(awk -v a=$QT -v b=$QS 'BEGIN { print a - b }')" "$(awk -v a=$QT -v b=$QS 'BEGIN { print 0.02 * (a - b) }')" "steady-state error KP e = tau_g(q_ss) (closed form $QT - $QS deg)"
# rise time: 90 % to 10 % of the step from Q0 to q_ss (linear between the rows)
TRM=$(awk -F'\t' -v q0=$Q0 -v qs=$QS '/^#/ { next } { e = ($2 - qs) / (q0 - qs)
	if (!t9 && pe > 0.9 && e <= 0.9) t9 = pt + (0.9 - pe) / (e - pe) * ($1 - pt)
	if (!t1 && pe > 0.1 && e <= 0.1) t1 = pt + (0.1 - pe) / (e - pe) * ($1 - pt)
	pe = e; pt = $1 } NR == 2 { pe = 1; pt = 0 } END { if (t1 && t9) printf "%.6g", t1 - t9 }' run.tsv)
[ -n "$TRM" ] || die "no 90-10 % crossing in the run"
near "$TRM" "$TR" "$(awk -v t=$TR 'BEGIN { print 0.1 * t }')" "rise time 90-10 % of the second-order closed form (wn $WN rad/s, zeta $ZETA)"
