# SPDX-License-Identifier: BSD-2-Clause
# markerik: IKCoordinateTasks with value_type from_file take their values from
# the set-up's <coordinate_file>, through the natural quintic spline OpenSim's
# GCVSplineSet(5, ..., 0) builds, at each frame's time.  The default model
# has no marker on toes_r, so mtp_angle_r is the task's alone: it must follow
# the file, while the marker-determined coordinates are still recovered.
. "$TESTDIR/../lib.sh"
awk 'BEGIN { OFS = "\t"; print "# time[s]\thip_flexion_r[deg]\tknee_angle_r[deg]\tankle_angle_r[deg]\thip_flexion_l[deg]";
	for (i = 0; i < 50; i++) { t = i / 100; w = 2 * 3.141592653589793 * t; print t, 30 * sin(w), 40 + 30 * sin(w), 10 * sin(w + 1), -20 * sin(w) } }' > motion.tsv
markerik -G motion.tsv -o walk.trc 2> err.txt || die "markerik -G: $(cat err.txt)"
# the coordinate file at half the rate: mtp_angle_r = 20 sin(2 pi t) deg, 0..0.48 s
awk 'BEGIN { print "coords\nversion=1\nnRows=25\nnColumns=2\ninDegrees=yes\nendheader\ntime\tmtp_angle_r"
	for (i = 0; i <= 24; i++) { t = i / 50; printf "%.10g\t%.15g\n", t, 20 * sin(2 * 3.141592653589793 * t) } }' > coords.mot
# every marker of the trial a task, and the from_file task
tasks=$(sed -n 4p walk.trc | tr '\t' '\n' | awk 'NF && $1 != "Frame#" && $1 != "Time" { printf "<IKMarkerTask name=\"%s\"><apply>true</apply><weight>1</weight></IKMarkerTask>\n", $1 }')
[ "$(printf '%s\n' "$tasks" | wc -l)" -ge 30 ] || die "marker names from walk.trc: $(sed -n 4p walk.trc)"
setup() {   # setup FILE COORDINATE_FILE TIME_RANGE
	{ printf '<?xml version="1.0" encoding="UTF-8"?>\n<OpenSimDocument Version="30000">\n<InverseKinematicsTool name="t">\n'
	  printf '<marker_file>walk.trc</marker_file>\n<coordinate_file>%s</coordinate_file>\n<time_range>%s</time_range>\n' "$2" "$3"
	  printf '<IKTaskSet name="t"><objects>\n%s\n' "$tasks"
	  printf '<IKCoordinateTask name="mtp_angle_r"><apply>true</apply><weight>1</weight><value_type>from_file</value_type></IKCoordinateTask>\n'
	  printf '</objects></IKTaskSet>\n</InverseKinematicsTool>\n</OpenSimDocument>\n'; } > "$1"
}
setup s.xml coords.mot "0 0.48"
markerik -q -s s.xml -o ik.tsv 2> err.txt || die "markerik from_file: $(cat err.txt)"
[ "$(grep -vc '^#' ik.tsv)" -eq 49 ] || die "49 frames expected: $(grep -vc '^#' ik.tsv)"
# at the file's samples the spline is the sample; between them it is the
# natural quintic spline of a sine sampled at 50 Hz: its error comes from the
# natural end conditions and decays away from each end by the root of the
# quintic Euler-Frobenius polynomial, -0.4305753471 per knot (so it is that
# spline and no other interpolant), to below 3e-6 deg in the middle
col ik.tsv time > t.col; col ik.tsv mtp_angle_r > v.col
paste t.col v.col | awk '{ printf "%s\t%.17g\n", $1, $2 - 20 * sin(2 * 3.141592653589793 * $1) }' > e.col
set -- $(awk '{ d = $2 < 0 ? -$2 : $2; k = int($1 * 100 + 0.5); e[k] = $2
	s = (k % 2 == 0) ? "s" : (k >= 15 && k <= 33) ? "m" : "e"; if (d > m[s]) m[s] = d }
	END { printf "%.12f %.12f %.12f %.6f %.6f\n", m["s"], m["m"], m["e"], e[11] / e[9], e[39] / e[41] }' e.col)
near "$1" 0 1e-7 "mtp_angle_r at the coordinate file's samples = the file (deg)"
near "$2" 0 3e-6 "mtp_angle_r between samples, 0.15..0.33 s: the spline of 20 sin(2 pi t) (deg)"
near "$3" 0 2e-3 "mtp_angle_r between samples near the ends (natural end conditions, deg)"
near "$4" -0.4305753471 0.01 "the end error decays by the quintic spline's root per knot (from 0 s)"
near "$5" -0.4305753471 0.01 "... and from 0.48 s"
for c in hip_flexion_r knee_angle_r ankle_angle_r hip_flexion_l; do
	w=$(col motion.tsv $c | sed -n 26p); g=$(col ik.tsv $c | sed -n 26p)
	near "$g" "$w" 1e-6 "$c at 0.25 s still recovered from the markers"
done
# without the task the marker-free coordinate stays where it starts
sed '/IKCoordinateTask/d' s.xml > none.xml
markerik -q -s none.xml -o none.tsv 2> err.txt || die "markerik without the task: $(cat err.txt)"
near "$(col none.tsv mtp_angle_r | sort -u)" 0 1e-12 "without the task mtp_angle_r stays at its default"
# the same file as an OpenSim 4 states file (radians, state path)
awk 'NR <= 4 || NR == 6 { print; next } NR == 5 { print "inDegrees=no"; next }
	NR == 7 { print "time\t/jointset/mtp_r/mtp_angle_r/value"; next }
	{ printf "%s\t%.17g\n", $1, $2 * 3.141592653589793 / 180 }' coords.mot > coords.sto
setup s4.xml coords.sto "0 0.48"
markerik -q -s s4.xml -o ik4.tsv 2> err.txt || die "markerik from_file .sto: $(cat err.txt)"
col ik4.tsv mtp_angle_r > a.col; col ik.tsv mtp_angle_r > b.col
near "$(paste a.col b.col | awk '{ d = $1 - $2; if (d < 0) d = -d; if (d > m) m = d } END { printf "%.12f\n", m }')" 0 1e-9 "an OpenSim 4 coordinate file (radians, /jointset/ path) gives the same angles"
# bad input
setup nf.xml Unassigned "0 0.48"
line=$(grep -n 'value_type>from_file' nf.xml | cut -d: -f1)
expect_fail 1 "nf.xml:$line: coordinate task 'mtp_angle_r': value_type from_file, but the set-up names no <coordinate_file>" markerik -q -s nf.xml -o x.tsv
[ ! -e x.tsv ] || die "x.tsv written"
awk 'NR == 7 { print "time\tmtp_angle_l"; next } { print }' coords.mot > nocol.mot
setup nc.xml nocol.mot "0 0.48"
expect_fail 1 "nc.xml:$line: coordinate task 'mtp_angle_r': value_type from_file, but nocol.mot has no column 'mtp_angle_r'" markerik -q -s nc.xml -o x.tsv
setup late.xml coords.mot "0 0.49"
expect_fail 1 "time 0.49 s is outside the coordinate file's 0..0.48 s" markerik -q -s late.xml -o x.tsv
[ ! -e x.tsv ] || die "x.tsv written after a failure"
pass "no output after a failure"
