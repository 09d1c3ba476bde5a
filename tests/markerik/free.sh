# SPDX-License-Identifier: BSD-2-Clause
# markerik -F: the default model's ground_pelvis weld becomes a 6-DoF joint
# (pelvis_tilt, _list, _rotation, _tx, _ty, _tz, OpenSim's names), so a trial
# that walks through the room is fitted; the pelvis-fixed model cannot follow
# it.  Markers generated from a known motion of the free model come back.
. "$TESTDIR/../lib.sh"
awk 'BEGIN { OFS = "\t"; print "# time[s]\tpelvis_tilt[deg]\tpelvis_list[deg]\tpelvis_rotation[deg]\tpelvis_tx[m]\tpelvis_ty[m]\tpelvis_tz[m]\thip_flexion_r[deg]\tknee_angle_r[deg]\tankle_angle_r[deg]\thip_flexion_l[deg]\tknee_angle_l[deg]";
	for (i = 0; i < 50; i++) { t = i / 100; w = 2 * 3.141592653589793 * t
		print t, 5 * sin(w), 3 * cos(w), 15 + 5 * sin(w), 0.3 + 1.2 * t, 0.93 + 0.02 * sin(2 * w), 0.1, 30 * sin(w), 40 + 30 * sin(w), 10 * sin(w + 1), -20 * sin(w), 30 - 20 * cos(w) } }' > walk.tsv
markerik -F -G walk.tsv -o walk.trc 2> err.txt || die "markerik -F -G: $(cat err.txt)"
markerik -F -o ik.tsv walk.trc 2> log.txt || die "markerik -F: $(cat log.txt)"
grep -q "20 free coordinates" log.txt || die "-F: 14 + 6 free coordinates expected: $(cat log.txt)"
# largest |error| of column c over the 50 frames
err_of() {
	col walk.tsv "$1" > w.col; col ik.tsv "$1" > g.col
	paste w.col g.col | awk 'NF == 2 { d = $1 - $2; if (d < 0) d = -d; if (d > m) m = d; n++ } END { if (n != 50) print "bad"; else printf "%.12f\n", m }'
}
for c in pelvis_tilt pelvis_list pelvis_rotation hip_flexion_r knee_angle_r ankle_angle_r hip_flexion_l knee_angle_l; do
	near "$(err_of $c)" 0 1e-6 "-F: $c recovered to 1e-6 deg"
done
for c in pelvis_tx pelvis_ty pelvis_tz; do
	near "$(err_of $c)" 0 1e-8 "-F: $c recovered to 1e-8 m"
done
# the same trial on the welded model: it cannot follow the pelvis
markerik -o fixed.tsv walk.trc 2> fixed.txt
rms=$(sed -n 's/.*marker RMS mean \([0-9.]*\) cm.*/\1/p' fixed.txt)
awk -v r="$rms" 'BEGIN { exit !(r > 10) }' || die "the welded model should miss the moving pelvis by > 10 cm RMS: '$rms' ($(cat fixed.txt))"
pass "without -F the welded pelvis misses the trial by $rms cm RMS"
# .mot output: OpenSim's pelvis columns (degrees, metres)
markerik -q -F -o ik.mot walk.trc || die "-F .mot"
grep -q "pelvis_tilt	pelvis_list	pelvis_rotation	pelvis_tx	pelvis_ty	pelvis_tz" ik.mot || die ".mot: no pelvis columns: $(grep '^time' ik.mot | cut -c1-200)"
pass ".mot carries pelvis_tilt .. pelvis_tz"
# a trial walking the other way, 2 m from the origin: the first frame starts
# from the weld's pose and still converges
awk 'BEGIN { OFS = "\t"; print "# time[s]\tpelvis_rotation[deg]\tpelvis_tx[m]\tpelvis_ty[m]\thip_flexion_r[deg]"
	for (i = 0; i < 20; i++) { t = i / 100; print t, 170, 2 - 1.2 * t, 0.93, 30 * sin(6 * t) } }' > back.tsv
markerik -F -G back.tsv -o back.trc && markerik -F -q -o back_ik.tsv back.trc || die "-F, turned round"
near "$(col back_ik.tsv pelvis_rotation | sed -n 1p)" 170 1e-6 "turned round: pelvis_rotation in the first frame"
near "$(col back_ik.tsv pelvis_tx | sed -n 1p)" 2 1e-8 "turned round: pelvis_tx in the first frame"
