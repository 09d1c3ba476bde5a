# SPDX-License-Identifier: BSD-2-Clause
# markerik against OpenSim 4.6 itself (PyPI's opensim wheel in
# build/venv-opensim: mk/opensim.sh) on OpenSim's Hamner running pipeline
# (../shared/reference/opensim/hamner_pipeline, its registered model and
# Tasks_IK.xml).  Skipped without ../shared, without the wheel, and in the
# sanitizer build.  osim_ik.py writes nothing beside the reference files.
# 1. marker kinematics: msk's model markers (markerik -G) at the poses of
#    OpenSim's own IK result are OpenSim's (Marker::getLocationInGround) at
#    the same poses, all 46 markers on every 60th frame;
# 2. the IK problem: OpenSim's InverseKinematicsTool run to accuracy 1e-8
#    on the trial's first frames gives msk's solution on every coordinate;
# 3. OpenSim's objective, computed by OpenSim, is no lower at its converged
#    pose than at msk's, and higher at the shipped IK result (accuracy 1e-4),
#    which is off the converged pose by more than 1 deg: the reason msk's
#    IK differs from the shipped result (markerik(1));
# 4. coordinate tasks (the IKTaskSet of Setup_Scale.xml's MarkerPlacer:
#    default and manual values, weight 1, against marker weights 1-50) on
#    the static trial with OpenSim's scaled model: OpenSim at accuracy 1e-8
#    and markerik agree, and the tasks pull as hard in both (the Assembler's
#    QValue goal is (q - v)^2 / 2 beside the markers' sum w r^2 / (2 W):
#    with the tasks weighted 2 W, as msk had it, pelvis tilt and list stayed
#    half as far from their task value 0 as OpenSim's).
. "$TESTDIR/../lib.sh"
[ "${MSK_SAN:-0}" = 1 ] && skip "OpenSim runs in Python: tested in the plain build's pass"
H=$SHARED/reference/opensim/hamner_pipeline
[ -f "$H/Setup_IK.xml" ] || skip "no $H"
opensim_python
os() { "$PY" "$TESTDIR/osim_ik.py" "$@"; }
reg=$H/outputReference/subject02_registered.osim
ref=$H/outputReference/ResultsIK/subject02_running_ik.mot
trc=$H/subject02_running.trc

# 1
markerik -m "$reg" -G "$ref" -o msk.trc 2>err.txt || die "markerik -G: $(cat err.txt)"
os markers "$reg" "$ref" 60 > os_mk.tsv 2>err.txt || die "OpenSim markers: $(tail -3 err.txt)"
# msk.trc: names on line 4, frame rows from line 6 (Frame# = row + 1), mm
set -- $(awk -F'\t' 'FNR == NR { if (FNR == 4) { for (i = 3; i <= NF; i++) if ($i != "") c[$i] = i }
		else if (FNR >= 6 && $1 != "") for (k in c) { x[$1 - 1, k] = $c[k]; y[$1 - 1, k] = $(c[k] + 1); z[$1 - 1, k] = $(c[k] + 2) }; next }
	{ if (!(($1, $3) in x)) { miss++; next }
	  d = sqrt((x[$1, $3] / 1000 - $4)^2 + (y[$1, $3] / 1000 - $5)^2 + (z[$1, $3] / 1000 - $6)^2); n++; if (d > w) { w = d; wn = $3 } }
	END { printf "%d %d %.3g %s\n", n, miss + 0, w, wn }' msk.trc os_mk.tsv)
[ "$1" -eq 460 ] && [ "$2" -eq 0 ] || die "marker positions compared: $1, missing in msk's: $2 (46 markers x 10 frames expected)"
near "$3" 0 1e-8 "46 markers x 10 frames at OpenSim's IK poses: msk's positions are OpenSim's (largest distance [m], $4; the .trc holds 10 digits of mm)"

# 2
os ik "$reg" "$trc" "$H/Tasks_IK.xml" 0 0.05 1e-8 os8.mot > os_ik.log 2>&1 || die "OpenSim IK: $(tail -3 os_ik.log)"
markerik -q -m "$reg" -s "$H/Setup_IK.xml" -t 0:0.05 -o msk.mot 2>err.txt || die "markerik: $(cat err.txt)"
# largest difference over the frames: rotations [deg], translations [m] (names *_t[xyz])
modiff() {
	awk 'FNR == 1 { f++ } /^endheader/ { h[f] = FNR + 1; next } h[f] && FNR == h[f] { for (i = 1; i <= NF; i++) nm[f, i] = $i; nc[f] = NF; next }
	h[f] && FNR > h[f] { r = FNR - h[f]; for (i = 1; i <= NF; i++) v[f, r, nm[f, i]] = $i; nr[f] = r }
	END { for (i = 2; i <= nc[2]; i++) { n = nm[2, i]; if (!((1, 1, n) in v)) { miss++; continue }
		for (r = 1; r <= nr[2]; r++) { d = v[1, r, n] - v[2, r, n]; if (d < 0) d = -d
			if (n ~ /_t[xyz]$/) { if (d > wt) wt = d } else if (d > wr) { wr = d; wn = n } } }
		printf "%d %d %d %.3g %.3g %s\n", nr[1], nr[2], miss + 0, wr, wt, wn }' "$1" "$2"
}
set -- $(modiff msk.mot os8.mot)
[ "$1" -eq 4 ] && [ "$2" -eq 4 ] && [ "$3" -eq 0 ] || die "frames msk $1, OpenSim $2, coordinates msk lacks $3"
near "$4" 0 0.005 "4 frames, OpenSim's IK at accuracy 1e-8 vs markerik: every rotation within 0.005 deg (largest [deg], $6)"
near "$5" 0 1e-5 "... every translation within 0.01 mm (largest [m])"
set -- $(modiff "$ref" os8.mot)
awk -v a="$4" 'BEGIN { exit !(a > 1) }' || die "the shipped IK result within 1 deg of OpenSim's converged one ($4 deg, $6): the premise of markerik(1) is gone"
pass "the shipped IK result (accuracy 1e-4) is off OpenSim's converged solution by up to $4 deg ($6) on these frames"

# 3
os cost "$reg" "$trc" "$H/Tasks_IK.xml" msk.mot os8.mot "$ref" > cost.tsv 2>err.txt || die "OpenSim cost: $(tail -3 err.txt)"
set -- $(awk '{ n++; if ($2 <= $3 * (1 + 1e-7)) a++; if ($4 > $2 * (1 + 1e-3)) b++; m += $2; o += $3; s += $4 }
	END { printf "%d %d %d %.6f %.6f %.6f\n", n, a, b, m / n, o / n, s / n }' cost.tsv)
[ "$1" -eq 4 ] || die "cost rows: $1"
[ "$2" -eq 4 ] || die "OpenSim's objective lower at its converged pose than at msk's in $((4 - $2)) frames: $(cat cost.tsv)"
pass "OpenSim's objective at msk's pose no higher than at its own converged pose in 4/4 frames (mean $4 vs $5 m^2)"
[ "$3" -eq 4 ] || die "the shipped result's objective not above msk's: $(cat cost.tsv)"
pass "... and higher at the shipped IK result in 4/4 frames (mean $6 m^2)"

# 4
awk '/<IKTaskSet/ { p = 1 } p { print } /<\/IKTaskSet>/ { p = 0 }' "$H/Setup_Scale.xml" > scale_tasks.xml
[ "$(grep -c '<IKCoordinateTask' scale_tasks.xml)" -eq 19 ] || die "Setup_Scale.xml's IKTaskSet: $(grep -c '<IKCoordinateTask' scale_tasks.xml) coordinate tasks, 19 expected"
os ik "$H/outputReference/subject02_scaled.osim" "$H/subject02_static.trc" scale_tasks.xml 0.5 0.55 1e-8 st_os8.mot > st_ik.log 2>&1 \
	|| die "OpenSim IK on the static trial: $(tail -3 st_ik.log)"
markerik -q -m "$H/outputReference/subject02_scaled.osim" -K scale_tasks.xml -t 0.5:0.55 -o st_msk.mot "$H/subject02_static.trc" 2>err.txt \
	|| die "markerik on the static trial: $(cat err.txt)"
set -- $(modiff st_msk.mot st_os8.mot)
[ "$1" -eq 4 ] && [ "$2" -eq 4 ] && [ "$3" -eq 0 ] || die "static: frames msk $1, OpenSim $2, coordinates msk lacks $3"
near "$4" 0 0.002 "static trial, 19 coordinate tasks: OpenSim at accuracy 1e-8 vs markerik, every rotation within 0.002 deg (largest [deg], $6)"
# the pull of a task: distance from the task value 0 of pelvis_tilt and pelvis_list, msk / OpenSim
r=$(awk 'FNR == 1 { f++ } /^endheader/ { h[f] = FNR + 1; next } h[f] && FNR == h[f] { for (i = 1; i <= NF; i++) if ($i == "pelvis_tilt" || $i == "pelvis_list") c[f, $i] = i; next }
	h[f] && FNR > h[f] { r = FNR - h[f]; v[f, r, "t"] = $(c[f, "pelvis_tilt"]); v[f, r, "l"] = $(c[f, "pelvis_list"]); nr = r }
	END { w = -1; for (r = 1; r <= nr; r++) for (k = 1; k <= 2; k++) { n = k == 1 ? "t" : "l"; q = v[1, r, n] / v[2, r, n]; d = q - 1; if (d < 0) d = -d
		if (d > w) { w = d; wq = q } }
		printf "%.6f\n", wq }' st_msk.mot st_os8.mot)
near "$r" 1 0.01 "... pelvis tilt and list, held to 0 by weight-1 tasks against the markers: msk's distance from 0 / OpenSim's (the ratio furthest from 1)"
