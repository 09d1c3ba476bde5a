#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# 20-validation.sh -- report step: the paper's static validations (Tables 8 and 9,
# Figs 9-14 and 16) with msk's momentarm and isometric, side by side with the
# paper's model, Arnold 2010 and the experiments as the paper quotes them
# (share/data/validation_paper.tsv).  Text to stdout, tables and plots in
# report/validation/.  Needs MSK_BIN, MSK_SHAREDIR; gnuplot optional.
set -eu
B=${MSK_BIN:?}
D=share/data/validation_paper.tsv
O=report/validation
mkdir -p "$O"
echo "== validation against the paper (Tables 8, 9; Figs 9-14, 16): $O/ =="
# ---- data ----
"$B/momentarm" -j knee_angle_r -r 0:120:1 -M bfsh_r,bflh_r,gaslat_r,gasmed_r,grac_r,sart_r,semimem_r,semiten_r > "$O/knee_moment_arms.tsv"
KP=hip_flexion_r=70,ankle_angle_r=0
"$B/isometric" -g knee-flexion -r 0:120:1 -p $KP > "$O/iso_knee_flexion.tsv"
"$B/isometric" -g knee-extension -r 0:120:1 -p $KP > "$O/iso_knee_extension.tsv"
"$B/isometric" -g ankle-dorsiflexion -r -40:30:0.5 -p knee_angle_r=80 > "$O/iso_ankle_dorsiflexion.tsv"
"$B/isometric" -M ankle-plantarflexion,gasmed_r,tibpost_r -j ankle_angle_r -r -40:30:0.5 -p knee_angle_r=80 > "$O/iso_ankle_plantarflexion.tsv"
"$B/isometric" -g ankle-plantarflexion -r -40:30:0.5 -p knee_angle_r=80 > "$O/iso_ankle_plantarflexion_table7.tsv"
"$B/isometric" -j hip_flexion_r -r -30:120:1 -a 0 > "$O/passive_hip_knee0.tsv"
"$B/isometric" -j hip_flexion_r -r -30:120:1 -a 0 -p knee_angle_r=60 > "$O/passive_hip_knee60.tsv"
# col FILE NAME: the values of a column by header name
col() { awk -F'\t' -v n="$2" '/^##/ { next } /^#/ { sub(/^# ?/, ""); for (i = 1; i <= NF; i++) { h = $i; sub(/\[.*$/, "", h); if (h == n) c = i }; next } c { print $c }' "$1"; }
# peak FILE COLUMN SIGN -> value angle
peak() { col "$1" "$2" > "$O/.y"; col "$1" "$(sed -n 's/^# \([^[]*\)\[.*/\1/p' "$1")" | paste - "$O/.y" |
	awk -v s="$3" '{ v = s * $2; if (NR == 1 || v > m) { m = v; a = $1 } } END { printf "%.3g\t%g\n", m, a }'; }
lit() { awk -F'\t' -v t="$1" -v i="$2" -v s="$3" '!/^#/ && $1 == t && $2 == i && $3 == s { v = ($4 == "NaN") ? "NR" : $4; a = ($5 == "NaN") ? "NR" : $5; printf "%s\t%s", v, a; f = 1 } END { if (!f) printf "-\t-" }' "$D"; }
# ---- Table 8 ----
echo
echo "Table 8: peak knee-flexion moment arm [cm] at knee angle [deg]; msk at hip 0, ankle 0"
{
printf '# muscle\tmsk[cm]\tmsk_angle[deg]\tpaper[cm]\tpaper_angle[deg]\tarnold[cm]\tarnold_angle[deg]\tspoor[cm]\tspoor_angle[deg]\tbuford[cm]\tbuford_angle[deg]\n'
for mu in bfsh bflh gaslat gasmed grac sart semimem semiten; do
	p=paper; [ "$mu" = semimem ] && p=paper_b
	printf '%s\t%s\t%s\t%s\t%s\t%s\n' $mu "$(peak "$O/knee_moment_arms.tsv" ${mu}_r 1)" "$(lit 8 $mu $p)" "$(lit 8 $mu arnold)" "$(lit 8 $mu spoor)" "$(lit 8 $mu buford)"
done
} > "$O/table8.tsv"
awk -F'\t' '/^#/ { printf "  %-9s %13s %13s %13s %13s %13s\n", "muscle", "msk", "paper", "Arnold", "Spoor", "Buford"; next }
	{ printf "  %-9s %6s @ %-5s %6s @ %-5s %6s @ %-5s %6s @ %-5s %6s @ %-5s\n", $1, $2, $3, $4, $5, $6, $7, $8, $9, $10, $11 }' "$O/table8.tsv"
echo "  (semimembranosus: the paper's cell is garbled, 5.7@25 or 4@60; 4@60 shown; see $D)"
# ---- Table 9 ----
echo
echo "Table 9: peak maximum isometric moment [N*m] at joint angle [deg]; knee: hip 70, ankle 0; ankle: knee 80"
{
printf '# movement\tmsk[N*m]\tmsk_angle[deg]\tpaper[N*m]\tpaper_angle[deg]\tarnold[N*m]\tarnold_angle[deg]\tdelp[N*m]\tdelp_angle[deg]\texperiments\n'
for mv in knee-flexion:1 knee-extension:-1 ankle-dorsiflexion:1 ankle-plantarflexion:-1; do
	n=${mv%:*}; s=${mv#*:}; f=$O/iso_$(echo $n | tr - _).tsv
	ex=$(awk -F'\t' -v i=$n '!/^#/ && $1 == 9 && $2 == i && $3 != "paper" && $3 != "arnold" && $3 != "delp" { printf "%s%s %s@%s", sep, $3, $4, $5; sep = ", " }' "$D")
	printf '%s\t%s\t%s\t%s\t%s\t%s\n' $n "$(peak "$f" moment $s)" "$(lit 9 $n paper)" "$(lit 9 $n arnold)" "$(lit 9 $n delp)" "$ex"
done
} > "$O/table9.tsv"
awk -F'\t' '/^#/ { printf "  %-21s %13s %13s %13s %13s  %s\n", "movement", "msk", "paper", "Arnold", "Delp", "experiments"; next }
	{ printf "  %-21s %6s @ %-5s %6s @ %-5s %6s @ %-5s %6s @ %-5s  %s\n", $1, $2, $3, $4, $5, $6, $7, $8, $9, $10 }' "$O/table9.tsv"
echo "  (plantarflexion: Table 7 group + gasmed_r + tibpost_r; Table 7's six muscles alone: $(peak "$O/iso_ankle_plantarflexion_table7.tsv" moment -1 | tr '\t' @))"
# ---- plots ----
if ! command -v gnuplot > /dev/null 2>&1; then echo "  (gnuplot not found: no plots)"; exit 0; fi
pts8() { for mu in "$@"; do awk -F'\t' -v i=$mu '!/^#/ && $1 == 8 && $2 == i && $4 != "NaN" && $3 != "paper_a" { s = $3; sub(/_b$/, "", s); print $5 "\t" $4 "\t" s "\t" s " " i }' "$D"; done; }
pts9() { awk -F'\t' -v i=$1 -v s=$2 '!/^#/ && $1 == 9 && $2 == i { print $5 "\t" s * $4 "\t" $3 "\t" $3 }' "$D"; }
plot() {  # name data titles pts title xlabel ylabel
	for fmt in png svg; do
		gnuplot -e "data='$2'; titles='$3'; pts='$4'; ttl='$5'; xl='$6'; yl='$7'; out='$O/$1.$fmt'; fmt='$fmt'" mk/plots/curves.gp 2>&1 |
			grep -v 'no valid points' >&2 || :   # empty marker sets are expected
	done
}
ma() { col "$O/knee_moment_arms.tsv" knee_angle_r > "$O/.x"; col "$O/knee_moment_arms.tsv" $1 > "$O/.a"; col "$O/knee_moment_arms.tsv" $2 > "$O/.b"; paste "$O/.x" "$O/.a" "$O/.b"; }
XL='knee flexion angle [deg]'; YL='knee flexion moment arm [cm]'
ma bfsh_r bflh_r > "$O/fig09.dat"; pts8 bfsh bflh > "$O/fig09.pts"
plot fig09_moment_arm_bfsh_bflh "$O/fig09.dat" "BFSH BFLH" "$O/fig09.pts" "Fig. 9: biceps femoris short and long head (hip 0, ankle 0)" "$XL" "$YL"
ma gaslat_r gasmed_r > "$O/fig10.dat"; pts8 gaslat gasmed > "$O/fig10.pts"
plot fig10_moment_arm_gaslat_gasmed "$O/fig10.dat" "GasLat GasMed" "$O/fig10.pts" "Fig. 10: gastrocnemius lateral and medial head" "$XL" "$YL"
ma grac_r sart_r > "$O/fig11.dat"; pts8 grac sart > "$O/fig11.pts"
plot fig11_moment_arm_grac_sart "$O/fig11.dat" "Gracilis Sartorius" "$O/fig11.pts" "Fig. 11: gracilis and sartorius" "$XL" "$YL"
ma semimem_r semiten_r > "$O/fig12.dat"; pts8 semimem semiten > "$O/fig12.pts"
plot fig12_moment_arm_semimem_semiten "$O/fig12.dat" "Semimembranosus Semitendinosus" "$O/fig12.pts" "Fig. 12: semimembranosus and semitendinosus" "$XL" "$YL"
col "$O/iso_knee_flexion.tsv" knee_angle_r > "$O/.x"; col "$O/iso_knee_flexion.tsv" moment > "$O/.a"; col "$O/iso_knee_extension.tsv" moment > "$O/.b"
paste "$O/.x" "$O/.a" "$O/.b" > "$O/fig13.dat"; { pts9 knee-flexion 1; pts9 knee-extension -1; } > "$O/fig13.pts"
plot fig13_isometric_knee "$O/fig13.dat" "flexion_group extension_group" "$O/fig13.pts" "Fig. 13: maximum isometric knee moment (hip 70, ankle 0; flexion > 0)" "knee flexion angle [deg]" "knee moment [N*m]"
col "$O/iso_ankle_dorsiflexion.tsv" ankle_angle_r > "$O/.x"; col "$O/iso_ankle_dorsiflexion.tsv" moment > "$O/.a"; col "$O/iso_ankle_plantarflexion.tsv" moment > "$O/.b"; col "$O/iso_ankle_plantarflexion_table7.tsv" moment > "$O/.c"
paste "$O/.x" "$O/.a" "$O/.b" "$O/.c" > "$O/fig14.dat"; { pts9 ankle-dorsiflexion 1; pts9 ankle-plantarflexion -1; } > "$O/fig14.pts"
plot fig14_isometric_ankle "$O/fig14.dat" "dorsiflexion plantarflexion_(+gasmed,tibpost) plantarflexion_(Table_7_only)" "$O/fig14.pts" "Fig. 14: maximum isometric ankle moment (knee 80; dorsiflexion > 0)" "ankle angle [deg] (dorsiflexion > 0)" "ankle moment [N*m]"
col "$O/passive_hip_knee0.tsv" hip_flexion_r > "$O/.x"; col "$O/passive_hip_knee0.tsv" moment > "$O/.a"; col "$O/passive_hip_knee60.tsv" moment > "$O/.b"
paste "$O/.x" "$O/.a" "$O/.b" > "$O/fig16.dat"; : > "$O/fig16.pts"
plot fig16_passive_hip "$O/fig16.dat" "knee_0_deg knee_60_deg" "$O/fig16.pts" "Fig. 16: passive hip flexion moment (a = 0, all muscles crossing the hip)" "hip flexion angle [deg]" "passive hip moment [N*m] (flexion > 0)"
rm -f "$O/.x" "$O/.a" "$O/.b" "$O/.c" "$O/.y"
echo "  plots: $(cd "$O" && ls *.png | tr '\n' ' ')"
