# SPDX-License-Identifier: BSD-2-Clause
# table8.sh -- the paper's Table 8: peak knee-flexion moment arm and its angle,
# muscles BFSH BFLH GasLat GasMed Gracilis Sartorius Semimembranosus Semitendinosus.
# Expected: share/data/validation_paper.tsv ("paper" = the paper's MSMS model, "arnold" =
# Arnold 2010 as the paper quotes it).  Two checks per muscle, each against either source:
#   peak:  msk's peak within 0.5 cm and 10 deg of the Table 8 peak;
#   point: msk's moment arm AT the Table 8 angle within 0.5 cm of the Table 8 value (the
#          Table 8 entry is a point of the paper's Figs 9-12; the check stays well posed
#          where a flat curve makes the peak angle ill-conditioned).
# Posture: hip 0, ankle 0, given explicitly.  The paper states none for Figs 9-12 (section
# III.A: "Fig. 9 to 12 shows knee flexion moment arms (obtained directly from MSMS)"); its
# "hip flexion angle of 70 deg and an ankle angle of 0 deg" is said of Fig. 13 (isometric
# knee moments), "knee flexion angle of 80 deg" of Fig. 14.  The posture hardly matters:
# over hip flexion 0/30/45/70/90 and ankle 0/-20 every peak changes by <= 0.03 cm, the
# angles by <= 3 deg except grac (75 deg at hip 0 down to 64.5 at hip 90).
# Knee 0..120 deg in 1 deg steps (every Table 8 angle is a whole degree).
# Muscles in TODO_PEAK / TODO_POINT disagree for reasons found (not tolerances):
#   msk's default model is Arnold's generic model: msk on Arnold's (scaled) .osim gives
#   OpenSim 4.6's moment arms (opensim.sh), its peaks are the default's times 1.11-1.13
#   (tibia factor 1.11334; gastrocnemii 1.04, femur 1.03707: their wraps are on the femur),
#   and the generic Rajagopal 2016 file gives the default's peaks for grac, sart, semimem,
#   semiten, gasmed to 0.01 cm.  Table 8's "Arnold" column is not what that model computes
#   in any posture (msk default | Arnold's own file | Table 8 "Arnold"):
#     bfsh 3.90@70 | 4.34@70 | 3.3@70     bflh 3.73@55 | 4.15@56 | 3.0@55
#     grac 4.71@75 | 5.24@76 | 4.1@70     sart 4.36@109 | 4.91@118 | 3.7@100
#     semimem 4.63@54 | 5.14@55 | 3.85@50 semiten 5.54@58 | 6.16@59 | 4.0@55
#     gaslat 2.77@57 | 2.89@54 | 2.8@80   gasmed 3.10@81 | 3.22@80 | 3.45@100
#   nor does a hinge-only moment arm (walker-knee r2 r3 t1 t2 frozen: <= 0.3 cm change) or
#   -dL/dq (momentarm -D: identical).  The paper's own model differs in geometry, as the
#   paper says ("the origin and insertion points ... type and number of wrapping objects
#   are not the same", section III.A).  Per muscle:
#   bfsh    peak 3.90 vs 3.35/3.3 (0.55 cm), point 3.90 at 70: one-joint, no posture helps.
#   gaslat, gasmed  peak angles 57, 81 vs 86/80, 99/100: flat curves (within 0.05 cm of
#           the peak over 42-68 and 71-91 deg); points agree (paper 2.6@86: 2.40; 3.2@99: 2.94).
#   grac    peak 4.71@75 vs 4.5@86 (11 deg) / 4.1@70 (0.6 cm); point 4.5@86: 4.63 agrees.
#   sart    4.36@109 vs 3.8@102 / 3.7@100; points 4.33 at 102 (0.53), 4.32 at 100.
#   semimem 4.63@54 vs Arnold 3.85@50; the paper's cell is unreadable (5.7@25 or 4@60).
# bflh and semiten pass both checks (semiten's peak angle 58 vs the paper's 68 is exactly
# at the 10 deg limit on this 1 deg grid: 57.5 on a 0.5 deg grid).  An earlier wrap spike
# near 100 deg (BFLH_at_gastroc_r) made this test fail, as it should.
. "$TESTDIR/../lib.sh"
D="$TESTDIR/../../share/data/validation_paper.tsv"
TODO_PEAK=" bfsh gaslat gasmed grac sart semimem "
TODO_POINT=" bfsh sart semimem "
momentarm -j knee_angle_r -r 0:120:1 -p hip_flexion_r=0,ankle_angle_r=0 \
	-M bfsh_r,bflh_r,gaslat_r,gasmed_r,grac_r,sart_r,semimem_r,semiten_r > ma.tsv || die "momentarm"
[ "$(col ma.tsv knee_angle_r | wc -l)" -eq 121 ] || die "ma.tsv: want 121 rows"
fails=0
# report KIND MUSCLE TODO-LIST TEXT RESULT
report() {
	case "$3" in
	*" $2 "*) case "$5" in
		ok*) echo "# TODO $2 $1 passes now (take it off the TODO list): $4:${5#ok}" ;;
		*) echo "# TODO $2 $1: $4; Table 8:${5#no}" ;;
		esac ;;
	*) case "$5" in
		ok*) pass "$2 $1: $4 matches${5#ok}" ;;
		*) echo "FAIL $2 $1: $4; Table 8:${5#no}"; fails=$((fails+1)) ;;
		esac ;;
	esac
}
for mu in bfsh bflh gaslat gasmed grac sart semimem semiten; do
	col ma.tsv knee_angle_r > x.txt; col ma.tsv ${mu}_r | paste x.txt - > c.txt
	set -- $(awk '{ if (NR == 1 || $2 > m) { m = $2; a = $1 } } END { print m, a }' c.txt)
	got=$1; ang=$2
	res=$(awk -F'\t' -v i=$mu -v g="$got" -v ga="$ang" '!/^#/ && $1 == 8 && $2 == i && $3 != "spoor" && $3 != "buford" && $4 == $4 {
		d = g - $4; if (d < 0) d = -d; e = ga - $5; if (e < 0) e = -e
		if (d <= 0.5 && e <= 10) ok = ok " " $3 "(" $4 "@" $5 ")"; all = all " " $3 "(" $4 "@" $5 ")" }
		END { print (ok != "" ? "ok" ok : "no" all) }' "$D")
	report peak $mu "$TODO_PEAK" "msk $got cm at $ang deg" "$res"
	# point: msk at each Table 8 angle (whole degrees on the 1 deg grid)
	res=$(awk -F'\t' -v i=$mu 'NR == FNR { r[$1 + 0] = $2; next }
		!/^#/ && $1 == 8 && $2 == i && $3 != "spoor" && $3 != "buford" && $4 == $4 && $5 == $5 {
		if (!(($5 + 0) in r)) { print "no angle " $5 " outside the sweep"; bad = 1; exit }
		d = r[$5 + 0] - $4; if (d < 0) d = -d; s = sprintf(" %s(%s@%s: msk %.2f)", $3, $4, $5, r[$5 + 0])
		if (d <= 0.5) ok = ok s; all = all s }
		END { if (!bad) print (ok != "" ? "ok" ok : "no" all) }' c.txt "$D")
	report point $mu "$TODO_POINT" "msk at the Table 8 angle" "$res"
done
[ "$fails" -eq 0 ] || die "$fails check(s) outside 0.5 cm / 10 deg of Table 8"
# every knee flexor has a positive (flexing) moment arm over 10..90 deg
awk -F'\t' '/^#/ { next } $1 >= 10 && $1 <= 90 { for (i = 2; i <= NF; i++) if ($i <= 0) { print $1, i; exit 1 } }' ma.tsv || die "a knee flexor with r <= 0 in 10..90 deg"
pass "all eight knee flexors have r > 0 over 10..90 deg"
# the one-joint bfsh does not depend on the hip; the two-joint semiten crosses it as a
# hip extensor (its knee moment arm changes by only 0.01 cm from hip 0 to hip 70)
momentarm -j knee_angle_r -r 60:60 -M bfsh_r,semiten_r -p hip_flexion_r=70 > h70.tsv || die "momentarm -p"
momentarm -j knee_angle_r -r 60:60 -M bfsh_r,semiten_r > h0.tsv || die "momentarm"
near "$(col h70.tsv bfsh_r)" "$(col h0.tsv bfsh_r)" 1e-9 "bfsh_r at knee 60: hip 70 = hip 0"
momentarm -j hip_flexion_r -r 0:0 -M bfsh_r,semiten_r -p knee_angle_r=60 > hip.tsv || die "momentarm -j hip"
near "$(col hip.tsv bfsh_r)" 0 1e-9 "bfsh_r: no hip flexion moment arm"
awk -v r="$(col hip.tsv semiten_r)" 'BEGIN { exit !(r < -2) }' || die "semiten_r hip flexion moment arm $(col hip.tsv semiten_r) cm, want < -2 (extensor)"
pass "semiten_r is a hip extensor: $(col hip.tsv semiten_r) cm at hip 0, knee 60"
