# SPDX-License-Identifier: BSD-2-Clause
# markerik on markers generated from a known motion of the default model
# (markerik -G): the motion comes back; .mot output with OpenSim's columns;
# the marker-error table; warm start over frames.
. "$TESTDIR/../lib.sh"
# a motion: hips, knees, ankles and subtalar swinging (degrees), 50 frames at 100 Hz
awk 'BEGIN { OFS = "\t"; print "# time[s]\thip_flexion_r[deg]\thip_adduction_r[deg]\thip_rotation_r[deg]\tknee_angle_r[deg]\tankle_angle_r[deg]\tsubtalar_angle_r[deg]\thip_flexion_l[deg]\tknee_angle_l[deg]\tankle_angle_l[deg]";
	for (i = 0; i < 50; i++) { t = i / 100; w = 2 * 3.141592653589793 * t;
		print t, 30 * sin(w), 5 * sin(2 * w), 10 * cos(w), 40 + 30 * sin(w), 10 * sin(w + 1), 5 * cos(w), -20 * sin(w), 50 + 20 * cos(w), -5 + 10 * cos(w) } }' > motion.tsv
markerik -G motion.tsv -o walk.trc 2>err.txt || die "markerik -G: $(cat err.txt)"
[ "$(sed -n 3p walk.trc | cut -f3,4,5)" = "$(printf '50\t39\tmm')" ] || die "trc header: $(sed -n 3p walk.trc)"
pass "-G writes a .trc: 50 frames, 39 markers, mm"
markerik -o ik.tsv -e err.tsv walk.trc 2>log.txt || die "markerik: $(cat log.txt)"
grep -q "markerik: 50 frames" log.txt || die "no summary: $(cat log.txt)"
pass "summary line on stderr"
for c in hip_flexion_r hip_adduction_r hip_rotation_r knee_angle_r ankle_angle_r subtalar_angle_r hip_flexion_l knee_angle_l ankle_angle_l hip_adduction_l; do
	w=$(awk -F'\t' -v c="$c" '
		FNR == 1 { f++; r = 0 }
		/^# / { for (i = 1; i <= NF; i++) { h = $i; sub(/^# /, "", h); sub(/\[.*$/, "", h); if (h == c) col[f] = i } next }
		/^#/ { next }
		{ r++; if (f == 1) v[r] = col[1] ? $col[1] : 0; else { d = v[r] - $col[2]; if (d < 0) d = -d; if (d > w) w = d; n++ } }
		END { if (n != 50 || !col[2]) print "bad"; else printf "%.9f\n", w }' motion.tsv ik.tsv)
	near "$w" 0 1e-6 "$c recovered to 1e-6 deg (largest error)"
done
r=$(awk -F'\t' '!/^#/ { if ($2 > w) w = $2 } END { printf "%.9f\n", w }' err.tsv)
near "$r" 0 1e-8 "marker RMS per frame (largest, m)"
[ "$(awk -F'\t' '!/^#/ && $7 == "best_practice"' err.tsv | wc -l)" -eq 50 ] || die "every frame best practice"
pass "error table: every frame within best practice"
# .mot output: OpenSim's header and column names, degrees, translations in m
markerik -q -o ik.mot walk.trc || die ".mot"
grep -q '^inDegrees=yes' ik.mot && grep -q '^endheader' ik.mot || die "no OpenSim header"
sed -n '/^endheader/{n;p;q}' ik.mot | grep -q "^time	lumbar_extension	" || die "columns: $(sed -n '/^endheader/{n;p;q}' ik.mot)"
pass ".mot with OpenSim's column names"
# a time range picks frames
markerik -q -t 0.1:0.2 walk.trc > part.tsv || die "-r"
[ "$(grep -vc '^#' part.tsv)" -eq 11 ] || die "-r 0.1:0.2: $(grep -vc '^#' part.tsv) frames, want 11"
pass "-r 0.1:0.2 gives 11 frames"
# an IKTaskSet: a task on a marker the trial lacks is listed; weights apply
cat > tasks.xml <<'X'
<?xml version="1.0" encoding="UTF-8"?>
<OpenSimDocument Version="30000">
<IKTaskSet name="t">
<objects>
<IKMarkerTask name="R.Heel"><apply>true</apply><weight>10</weight></IKMarkerTask>
<IKMarkerTask name="R.Knee.Lat"><apply>false</apply><weight>1</weight></IKMarkerTask>
<IKCoordinateTask name="mtp_angle_r"><apply>true</apply><weight>1</weight><value_type>manual_value</value_type><value>0.1</value></IKCoordinateTask>
</objects>
</IKTaskSet>
</OpenSimDocument>
X
markerik -K tasks.xml -t 0:0.05 walk.trc > t.tsv 2> log.txt && die "one marker task is too few for 14 coordinates: must fail"
grep -q "too few markers" log.txt || die "no 'too few markers' message: $(cat log.txt)"
pass "one marker task for 14 free coordinates: singular frames reported, exit 1"
