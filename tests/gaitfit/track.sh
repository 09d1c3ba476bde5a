# SPDX-License-Identifier: BSD-2-Clause
# Walking mode (-W): a reduced fit (0.08 s of subject01 walk1 from the right
# heel strike: 80 control intervals, seconds) tracks every free coordinate of
# both legs and the free pelvis; bad input: missing coordinate, ground
# reactions not covering the cycle, no heel strike, bounds that cannot be met,
# non-convergence (exit 1, best tables written); the plates' columns of the
# ground-reaction table against the force-plate file.  Needs ../shared.
. "$TESTDIR/../lib.sh"
O=$SHARED/reference/opensim
[ -f "$O/subject01_walk1_ik.mot" ] && [ -f "$O/gait2392_pipeline/subject01_walk1_grf.xml" ] || skip "no ../shared reference (subject01 walk1)"
IK=$O/subject01_walk1_ik.mot
XML=$O/gait2392_pipeline/subject01_walk1_grf.xml
val() { awk -F'\t' -v k="$2" '$1 == k { print $2 }' "$1"; }
gaitfit -W -q -E 0.619,0.699 -f "$IK" -X knee_angle_r,knee_angle_l -y "$XML" -o exc.tsv -Q st.tsv -O w -J fit.msk > rep.tsv 2> err.txt ||
	die "reduced fit: $(cat err.txt)"
pass "reduced fit runs (exit 0)"
# tracking: sagittal joints within 1 deg, the others within 2, pelvis within 1 cm
for j in hip_flexion_r knee_angle_r hip_flexion_l knee_angle_l pelvis_tilt; do
	v=$(val rep.tsv rmse.$j); awk -v v="$v" 'BEGIN { exit !(v >= 0 && v <= 1) }' || die "$j RMSE $v deg > 1"; pass "$j RMSE $v deg <= 1"
done
for j in hip_adduction_r hip_rotation_r hip_adduction_l pelvis_list pelvis_rotation; do
	v=$(val rep.tsv rmse.$j); awk -v v="$v" 'BEGIN { exit !(v >= 0 && v <= 2) }' || die "$j RMSE $v deg > 2"; pass "$j RMSE $v deg <= 2"
done
for j in pelvis_tx pelvis_ty pelvis_tz; do
	v=$(val rep.tsv rmse.$j); awk -v v="$v" 'BEGIN { exit !(v >= 0 && v <= 0.01) }' || die "$j RMSE $v m > 0.01"; pass "$j RMSE $v m <= 0.01"
done
# the tables: 41 frames (0.08 s at 1 ms intervals + the end) ... 81 frames; excitation rows 1 + 2 (frames - 1)
nf=$(grep -vc '^#' st.tsv)
[ "$nf" -eq 81 ] || die "states: $nf frames, want 81"; pass "states: 81 frames"
[ "$(grep -vc '^#' exc.tsv)" -eq 161 ] || die "excitation rows"; pass "excitation table: 161 rows (start + 2 per interval)"
[ "$(grep '^# ' exc.tsv | tr '\t' '\n' | grep -c '\.excitation$')" -eq 88 ] || die "88 excitation columns"; pass "88 muscle columns"
awk -F'\t' '/^# / { for (i = 2; i <= NF; i++) if ($i ~ /\.excitation$/) e[i] = 1; next } !/^#/ { for (i in e) if ($i < 0 || $i > 1) bad = 1 } END { exit bad }' exc.tsv || die "excitations in [0, 1]"
pass "excitations in [0, 1]"
# the re-run: simulate on the table alone gives the fit's states (walk.sh checks every coordinate)
simulate -q exc.tsv > re.tsv || die "simulate exc.tsv"
for j in pelvis_ty knee_angle_r hip_flexion_l; do
	d=$(awk -F'\t' -v j="$j" 'FNR == 1 { f++ } /^##/ { next } /^#/ { for (i = 1; i <= NF; i++) { h = $i; sub(/^# /, "", h); sub(/\[.*$/, "", h); if (h == j) c[f] = i }; next }
		f == 1 { v[sprintf("%.6f", $1)] = $c[1]; next } { k = sprintf("%.6f", $1); if (k in v) { x = v[k] - $c[2]; x = x < 0 ? -x : x; if (x > m) m = x; n++ } } END { printf "%.3g %d", m, n }' st.tsv re.tsv)
	awk -v d="$d" 'BEGIN { split(d, a, " "); exit !(a[1] <= 1e-4 && a[2] == 81) }' || die "re-run $j off the fit: $d"
	pass "re-run: $j within 1e-4 of the fit (max $d frames)"
done
grep -q '^## msk-state: -k 0.0005' exc.tsv || die "msk-state line"; pass "msk-state line with the step"
for f in w.ref.tsv w.muscles.tsv w.grf.tsv w.residuals.tsv fit.msk; do [ -s "$f" ] || die "$f missing"; done; pass "-O tables and -M model written"
# the plates' columns of the ground-reaction table are the force plates at the
# first frame (the .mot linearly interpolated; right foot ground_force_vy,
# left 1_ground_force_vy): a swapped foot or column would miss by hundreds of N
M=$O/gait2392_pipeline/subject01_walk1_grf.mot
t0=$(awk -F'\t' '!/^#/ { print $1; exit }' w.grf.tsv)
for c in plate_ground_force_vy:ground_force_vy plate_1_ground_force_vy:1_ground_force_vy; do
	want=$(awk -v t="$t0" -v n="${c#*:}" '/endheader/ { f = 1; next } f && !h { for (i = 1; i <= NF; i++) if ($i == n) k = i; h = 1; next }
		f && $1 + 0 >= t { print (pt == "" ? $k : pv + (t - pt) / ($1 - pt) * ($k - pv)); exit } f { pt = $1; pv = $k }' "$M")
	[ -n "$want" ] || die "test set-up: ${c#*:} at $t0 s in $M"
	near "$(col w.grf.tsv "${c%%:*}" | head -1)" "$want" 2 "${c%%:*} at $t0 s = the plates' ${c#*:}"
done
# the reference column of the states file starts at the reference: pelvis_tx within 1 mm at t0
near "$(col st.tsv pelvis_tx | head -1)" "$(col w.ref.tsv pelvis_tx | head -1)" 0.001 "initial pelvis_tx = reference"
# not converged: an accept bound no fit meets -> exit 1, tables still written
expect_fail 1 "did not converge" gaitfit -W -q -A 0.0001 -E 0.619,0.639 -f "$IK" -X knee_angle_r,knee_angle_l -y "$XML" -o nc.tsv
[ -s nc.tsv ] || die "non-converged: table written"; pass "non-converged: best table written"
# bad input: a reference without hip_rotation_l
awk -F'\t' -v OFS='\t' '/^time/ { for (i = 1; i <= NF; i++) if ($i == "hip_rotation_l") c = i } c { $c = ""; sub(/\t\t/, "\t") } { print }' "$IK" |
	sed 's/hip_rotation_l\t//' > noroth.mot
grep -q hip_rotation_l noroth.mot && die "test set-up: column still there"
expect_fail 1 "missing coordinate 'hip_rotation_l'" gaitfit -W -q -E 0.619,0.639 -f noroth.mot -X knee_angle_r,knee_angle_l -y "$XML" -o bad.tsv
[ -e bad.tsv ] && die "bad reference: no output"; pass "missing coordinate: no output"
# ground reactions that end before the cycle does (a TSV of the plates up to 0.65 s)
awk 'f && !h { printf "# "; gsub(/ +/, ""); print; h = 1; next } f { if ($1 + 0 <= 0.65) print; next } /endheader/ { f = 1 }' "$O/gait2392_pipeline/subject01_walk1_grf.mot" |
	sed 's/^\(# .*\)$/\1/' > short_grf.tsv
expect_fail 1 "do not cover the cycle" gaitfit -W -q -E 0.619,0.699 -f "$IK" -X knee_angle_r,knee_angle_l -y short_grf.tsv -o bad.tsv
grep -q "short_grf.tsv:" err.txt || die "the message names the file"; pass "names the ground-reaction file"
[ -e bad.tsv ] && die "no output"; pass "short ground reactions: no output"
# no heel strike: the plates with every vertical force 0, no -E
awk -F'\t' -v OFS='\t' '/^# / { for (i = 1; i <= NF; i++) if ($i ~ /ground_force_vy/) z[i] = 1; print; next } { for (i in z) $i = 0; print }' short_grf.tsv > flat_grf.tsv
expect_fail 1 "no heel strike of the right foot detected" gaitfit -W -q -f "$IK" -X knee_angle_r,knee_angle_l -y flat_grf.tsv -o bad.tsv
[ -e bad.tsv ] && die "no output"; pass "no heel strike: no output"
# excitation bounds that cannot be met
expect_fail 1 "cannot be met" gaitfit -W -q -U 0.6:0.2 -E 0.619,0.639 -f "$IK" -X knee_angle_r,knee_angle_l -y "$XML" -o bad.tsv
[ -e bad.tsv ] && die "no output"; pass "impossible bounds: no output"
# usage
expect_fail 2 "needs -o FILE" gaitfit -W -f "$IK"
expect_fail 2 "does not apply to -W" gaitfit -W -K 4 -f "$IK" -o x.tsv
