# SPDX-License-Identifier: BSD-2-Clause
# mkmodel -x writes the passive joint moments and the joint stops of msk's
# simulator (msk_passive.h) as ExpressionBasedCoordinateForce:
# 1. the default model: one passive moment and one stop per free rotational
#    coordinate of the hips, knees, ankles, subtalar and mtp joints (14 + 14);
#    the import recognises them (nothing reported as not mapped) and a second
#    export writes the same expressions; an edited expression is reported;
# 2. OpenSim 4.6 (build/venv-opensim; skipped without it) computes the
#    generalised force of each at a few coordinate values and speeds equal
#    to the law of Falisse et al. 2019 / 2022 (the numbers of PredSim's
#    PassiveMomentsData, knee flexion-positive, written out below) and to
#    the one-sided stop spring-damper (2000 N m/rad, 20 N m s/rad), to 1e-9.
. "$TESTDIR/../lib.sh"

# 1
mkmodel -x d.osim default 2> rep.txt || die "export: $(cat rep.txt)"
[ "$(grep -c '<ExpressionBasedCoordinateForce name="[a-z_]*_passive"' d.osim)" -eq 14 ] &&
	[ "$(grep -c '<ExpressionBasedCoordinateForce name="[a-z_]*_stop"' d.osim)" -eq 14 ] ||
	die "passive forces in d.osim: $(grep -c ExpressionBasedCoordinateForce d.osim)"
grep -q "14 passive joint moments and 14 joint stops of msk's simulator written as ExpressionBasedCoordinateForce" rep.txt ||
	die "not reported: $(cat rep.txt)"
mkmodel -i d.osim -o d.msk 2> imp.txt || die "import: $(cat imp.txt)"
! grep -q "ExpressionBasedCoordinateForce" imp.txt || die "the import does not recognise them: $(cat imp.txt)"
mkmodel -q -x d2.osim ./d.msk || die "second export"
grep '<expression>' d.osim > a.txt; grep '<expression>' d2.osim > b.txt
[ "$(wc -l < a.txt)" -eq 28 ] && cmp -s a.txt b.txt || die "expressions differ after import and export: $(diff a.txt b.txt | head -3)"
pass "default model: 14 passive moments and 14 stops as ExpressionBasedCoordinateForce, recognised by the import, the same after import and export"
sed 's/(20)\*qdot/(21)*qdot/' d.osim > e.osim
mkmodel -i e.osim -o e.msk 2> imp.txt || die "import of the edited file"
grep -q "not mapped: .*14 ExpressionBasedCoordinateForce" imp.txt || die "an edited stop law is not reported: $(cat imp.txt)"
pass "an edited expression is reported as not mapped"

# 2
[ "${MSK_SAN:-0}" = 1 ] && { echo "skipped: OpenSim part (runs in Python: tested in the plain build's pass)"; exit 0; }
ROOT=$(cd "$TESTDIR/../.." && pwd)
PY=$(cd "$ROOT" && MSK_OSIM_VENV=$ROOT/build/venv-opensim sh mk/opensim.sh) || { echo "skipped: OpenSim part (pip install opensim cannot be installed)"; exit 0; }
S=-0.6:0,-0.6:5,-0.6:-5,-0.5:0,-0.1:1,-0.1:30,0:0,0.3:1,1:-2,1.6:0.5,2.0:0,2.2:1,2.2:-20,2.2:-200,2.3:0
"$PY" "$TESTDIR/osim_coordforce.py" d.osim "$S" hip_flexion_r_passive knee_angle_r_passive ankle_angle_l_passive \
	mtp_angle_r_passive knee_angle_r_stop hip_flexion_l_stop 2> err.txt > os.tsv || die "OpenSim: $(tail -3 err.txt)"
# FORCE K1 K2 K3 K4 TH1 TH2 KLIN D (passive) or FORCE stop -> "worst-relative-difference states engaged"
check() {
	awk -v P="$*" 'BEGIN { n = split(P, p, " ") } $1 == p[1] { q = $2; v = $3
		if (p[2] == "stop") { f = 0; K = 2000; D = 20
			if (q > $6) { f = -(K * (q - $6) + D * v); if (f > 0) f = 0 }
			if (q < $5) { f = K * ($5 - q) - D * v; if (f < 0) f = 0 } }
		else f = p[2] * exp(p[3] * (q - p[7])) + p[4] * exp(p[5] * (q - p[6])) - p[8] * q - p[9] * v
		d = $4 - f; if (d < 0) d = -d; s = (f < 0 ? -f : f); if (s < 1) s = 1; if (d / s > w) w = d / s; k++; if ($4 != 0) nz++ }
		END { printf "%.3g %d %d\n", w, k, nz }' os.tsv
}
set -- $(check hip_flexion_r_passive -2.44 5.05 1.51 -21.88 -0.6981 1.81 0 0.1)
near "$1" 0 1e-9 "hip_flexion_r passive moment, $2 states: OpenSim = Falisse 2019 (relative)"
set -- $(check knee_angle_r_passive -11.03 11.33 6.09 -33.94 -0.13 2.4 0 0.1)
near "$1" 0 1e-9 "knee_angle_r passive moment, $2 states: OpenSim = Falisse 2019, knee flexion-positive (relative)"
set -- $(check ankle_angle_l_passive -2.03 38.11 0.18 -12.12 -0.74 0.52 0 0.1)
near "$1" 0 1e-9 "ankle_angle_l passive moment, $2 states: OpenSim = Falisse 2019 (relative)"
set -- $(check mtp_angle_r_passive 0 0 0 0 0 0 25 2)
near "$1" 0 1e-9 "mtp_angle_r passive moment, $2 states: OpenSim = Falisse 2022's 25 N m/rad, 2 N m s/rad spring (relative)"
set -- $(check knee_angle_r_stop stop)
near "$1" 0 1e-9 "knee_angle_r stop, $2 states ($3 engaged): OpenSim = the one-sided spring-damper (relative)"
[ "$3" -ge 4 ] || die "knee_angle_r: only $3 states beyond the range"
set -- $(check hip_flexion_l_stop stop)
near "$1" 0 1e-9 "hip_flexion_l stop, $2 states ($3 engaged): OpenSim = the one-sided spring-damper (relative)"
[ "$3" -ge 4 ] || die "hip_flexion_l: only $3 states beyond the range"
exit 0
