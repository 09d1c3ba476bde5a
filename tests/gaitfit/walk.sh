# SPDX-License-Identifier: BSD-2-Clause
# Walking mode (-W) on a reference the project makes itself (no ../shared):
# the default model standing on the level floor (knees and ankles 22 deg,
# pelvis free, 3 mm into the contact), driven by the shipped normal-gait
# excitations (fesgen -G normal) for 0.15 s: it sags and its hips extend,
# with the ground reactions the contact gives.  gaitfit -W tracks 0.08 s of
# that motion (80 control intervals), and
#  1. tracking: issue 10's bounds (sagittal hips, knees, pelvis tilt 1 deg
#     RMS, the other hip and pelvis angles 2 deg, the pelvis 1 cm, as
#     track.sh on subject01) against the reference the fit tracked (the
#     known motion low-pass filtered at 6 Hz, its pelvis height shifted so
#     that the stance foot indents 6 mm), and 2 deg and 1 cm against the
#     known motion itself (the filter's loss is in that error);
#  2. the re-run: `simulate fit.tsv` alone (the table's msk-state line: the
#     fit's model, the floor, -F -f -T, every coordinate's value and speed,
#     the pelvis's included; the reserves and the pelvis residuals as input
#     columns) gives the fit's states on every coordinate within 1e-4 deg
#     (1e-6 m) and its ground reactions within 1e-3 N at every frame (the
#     same integration: they agree to the tables' 10 digits).
. "$TESTDIR/../lib.sh"
pose=knee_angle_r=22,knee_angle_l=22,ankle_angle_r=22,ankle_angle_l=22,pelvis_ty=0.969
fesgen -G normal -t 0.2 > fes.tsv || die "fesgen"
simulate -q -F -f -T -G floor -k 0.0005 -d 0.001 -t 0.15 -p "$pose" fes.tsv > ref.tsv || die "the reference run"
pass "reference: simulate -F -f -T -G floor, 0.15 s"
gaitfit -W -q -A 10 -E 0.02,0.1 -f ref.tsv -o fit.tsv -Q st.tsv -O w > rep.tsv 2> err.txt || die "fit: $(cat err.txt)"
pass "gaitfit -W on the simulated reference (exit 0)"
[ -s fit.msk ] || die "the model beside -o (fit.msk)"; pass "the fit's model written beside the table"
grep -q '^## msk-state: .* -F -f -T -G floor -m \./fit\.msk ' fit.tsv || die "msk-state line: $(grep msk-state fit.tsv | cut -c1-200)"
grep '^## msk-state:' fit.tsv | grep -q 'pelvis_tx=.*-w .*pelvis_tx=' || die "pelvis value and speed in the msk-state line"
pass "msk-state line: model, floor, flags, pelvis value and speed"
# max |a - b| per coordinate (A's columns found in B by name) at the common times; RMS too
cmpt() { awk -F'\t' -v want="$3" 'FNR == 1 { f++ } /^##/ { next }
	/^#/ { sub(/^# ?/, ""); for (i = 1; i <= NF; i++) { h = $i; sub(/\[.*$/, "", h); nm[f, i] = h; c[f, h] = i } n[f] = NF; next }
	f == 1 { k = sprintf("%.6f", $1); for (i = 2; i <= NF; i++) a[k, nm[1, i]] = $i; t[k] = 1; next }
	f == 2 { k = sprintf("%.6f", $1); if (!(k in t)) next; rows++
		for (i = 2; i <= n[1]; i++) { h = nm[1, i]; if (!((2, h) in c) || (want != "" && h !~ want)) continue
			d = a[k, h] - $(c[2, h]); s[h] += d * d; m[h] = (d < 0 ? -d : d) > m[h] ? (d < 0 ? -d : d) : m[h]; q[h]++ } }
	END { for (h in q) printf "%s\t%.6g\t%.6g\n", h, m[h], sqrt(s[h] / q[h]); printf "rows\t%d\t%d\n", rows, rows }' "$1" "$2"; }
cmpt st.tsv w.ref.tsv '^(hip|knee|ankle|subtalar|mtp|pelvis)_' > track.txt
cmpt st.tsv ref.tsv '^(hip|knee|ankle|subtalar|mtp|pelvis)_' > known.txt
[ "$(awk '$1 == "rows" { print $2 }' track.txt)" -eq 81 ] || die "81 frames against the reference"
[ "$(awk '$1 == "rows" { print $2 }' known.txt)" -eq 81 ] || die "81 frames against the known motion"
# the bounds of issue 10 (as track.sh on subject01) against the reference the
# fit tracked (low-pass filtered at 6 Hz, pelvis height shifted), and 2 deg
# (the held-out bound) and 1 cm against the known motion itself
rms() { awk -v j="$2" '$1 == j { print $3 }' "$1"; }
for j in hip_flexion_r knee_angle_r hip_flexion_l knee_angle_l pelvis_tilt hip_adduction_r hip_rotation_r hip_adduction_l hip_rotation_l pelvis_list pelvis_rotation; do
	case $j in hip_flexion*|knee*|pelvis_tilt) b=1 ;; *) b=2 ;; esac
	v=$(rms track.txt $j); k=$(rms known.txt $j)
	awk -v v="$v" -v b="$b" 'BEGIN { exit !(v != "" && v <= b) }' || die "$j RMSE $v deg > $b (the tracked reference)"
	awk -v v="$k" 'BEGIN { exit !(v != "" && v <= 2) }' || die "$j RMSE $k deg > 2 against the known motion"
	pass "$j: RMSE $v deg <= $b (tracked reference), $k deg <= 2 (known motion)"
done
for j in pelvis_tx pelvis_ty pelvis_tz; do
	v=$(rms track.txt $j); k=$(rms known.txt $j)
	awk -v v="$v" -v k="$k" 'BEGIN { exit !(v != "" && v <= 0.01 && k != "" && k <= 0.01) }' || die "$j RMSE $v m (tracked), $k m (known) > 0.01"
	pass "$j: RMSE $v m (tracked reference), $k m (known motion) <= 0.01"
done
# the re-run: the table alone
simulate -q fit.tsv > re.tsv 2> err.txt || die "simulate fit.tsv: $(cat err.txt)"
cmpt st.tsv re.tsv '' > rerun.txt
[ "$(awk '$1 == "rows" { print $2 }' rerun.txt)" -eq 81 ] || die "re-run: 81 frames"
[ "$(grep -c '_' rerun.txt)" -ge 20 ] || die "re-run: the coordinates compared"
awk -F'\t' '$1 != "rows" && $1 !~ /activation/ { b = $1 ~ /_t[xyz]$/ ? 1e-6 : 1e-4; if (!($2 <= b)) { print $1, $2; bad = 1 } } END { exit bad }' rerun.txt ||
	die "re-run off the fit: $(sort -k2 -g rerun.txt | tail -3 | tr '\n' ' ')"
pass "re-run: every coordinate within 1e-4 deg (1e-6 m) of the fit (worst $(awk '$1 != "rows" && $1 !~ /activation/' rerun.txt | sort -k2 -g | tail -1 | cut -f1,2))"
awk -F'\t' '$1 ~ /activation/ && !($2 <= 1e-6) { bad = 1 } END { exit bad }' rerun.txt || die "re-run: activations"
pass "re-run: activations within 1e-6"
sed 's/\t1_ground_force_v/\tl_ground_force_v/g; s/\tground_force_v/\tr_ground_force_v/g' w.grf.tsv > grf.tsv
cmpt grf.tsv re.tsv '_ground_force_v' > grf.txt
[ "$(grep -c ground_force grf.txt)" -eq 6 ] || die "re-run: six ground-reaction columns"
awk -F'\t' '$1 != "rows" && !($2 <= 1e-3) { bad = 1 } END { exit bad }' grf.txt || die "re-run: ground reactions $(cat grf.txt | tr '\n' ' ')"
pass "re-run: ground reactions within 1e-3 N (peak $(awk -F'\t' '!/^#/ && $3 > m { m = $3 } END { print m }' grf.tsv) N right vertical)"
# the table's input columns: 88 excitations, 14 reserves, the pelvis wrench
h=$(grep '^# ' fit.tsv | tr '\t' '\n')
[ "$(echo "$h" | grep -c '\.excitation$')" -eq 88 ] || die "88 excitation columns"
[ "$(echo "$h" | grep -c '\.torque\[N\*m\]$')" -eq 14 ] || die "14 reserve columns"
[ "$(echo "$h" | grep -c '^pelvis\.\(force_[xyz]\[N\]\|moment_[xyz]\[N\*m\]\)$')" -eq 6 ] || die "6 pelvis wrench columns"
pass "table: 88 excitations, 14 <coord>.torque reserves, the pelvis wrench"
# the re-run needs the residuals: without the wrench columns it leaves the fit
awk -F'\t' -v OFS='\t' '/^##/ { print; next } /^#/ { for (i = 1; i <= NF; i++) if ($i ~ /^pelvis\./) x[i] = 1 } { o = ""; for (i = 1; i <= NF; i++) if (!(i in x)) o = o (o == "" ? "" : OFS) $i; print o }' fit.tsv > nowrench.tsv
simulate -q nowrench.tsv > re2.tsv || die "re-run without the wrench"
cmpt st.tsv re2.tsv '^pelvis_ty$' > off.txt
awk '$1 == "pelvis_ty" { exit !($2 > 1e-4) }' off.txt || die "without the residual wrench the re-run should leave the fit ($(cat off.txt | tr '\n' ' '))"
pass "without the residual wrench the re-run leaves the fit (pelvis_ty $(awk '$1 == "pelvis_ty" { print $2 }' off.txt) m)"
# -I with -F: the pelvis's value from a states table (the fit's first frame, 1 cm higher)
awk -F'\t' -v OFS='\t' '/^##/ { print; next } /^#/ { for (i = 1; i <= NF; i++) if ($i == "pelvis_ty[m]") c = i; print; next } !d { $c += 0.01; d = 1 } { print }' st.tsv > st_up.tsv
ty0=$(col st.tsv pelvis_ty | head -1)
simulate -q -t 0.0205 -I st_up.tsv fit.tsv > up.tsv || die "simulate -I st_up.tsv fit.tsv"
near "$(col up.tsv pelvis_ty | head -1)" "$(awk -v a="$ty0" 'BEGIN { print a + 0.01 }')" 1e-9 "-I: the free pelvis starts at the states table's pelvis_ty"
# bad input: the pelvis's coordinates without -F; a wrench without a free pelvis, a wrench column of a body that is not the pelvis
printf '# time[s]\tpelvis.force_x[N]\n0\t1\n0.01\t1\n' > w.tsv
printf '# time[s]\tbflh_r.excitation\n0\t0\n0.01\t0\n' > z.tsv
expect_fail 1 "the pelvis's six coordinates need a free pelvis: -F" simulate -z -p pelvis_ty=1 z.tsv
expect_fail 1 "the pelvis's six coordinates need a free pelvis: -F" simulate -z -w pelvis_tx=1 z.tsv
expect_fail 1 "w.tsv: column 'pelvis.force_x': a wrench on the pelvis needs a free pelvis (-F)" simulate -z w.tsv
printf '# time[s]\tpelvis.force_q[N]\n0\t1\n0.01\t1\n' > w.tsv
expect_fail 1 "column 'pelvis.force_q': not 'pelvis.force_x' .. 'pelvis.moment_z'" simulate -z -F w.tsv
printf '# time[s]\tpelvis.force_x[N*m]\n0\t1\n0.01\t1\n' > w.tsv
expect_fail 1 "column 'pelvis.force_x': unit 'N\*m' (want N)" simulate -z -F w.tsv
