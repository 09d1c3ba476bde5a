# SPDX-License-Identifier: BSD-2-Clause
# isometric on imported OpenSim models uses each muscle class's own curves
# (lib/muscle.c): the same model with its 'curves' records removed is the
# paper's Hill law, so the two tables show what the curves change.  Expected,
# and why:
#  - Arnold 2010 (Schutte1993 splines): the passive curve reaches 2 F0 at
#    1.6 lopt where the paper's reaches 1 F0, so the passive hip-extension
#    moment at 70 deg of hip flexion (hamstrings, glutei stretched) is
#    larger in magnitude with the curves;
#  - Rajagopal 2016 (Millard2012): its fibre passive curve reaches F0 at
#    70 % strain, the paper's at 60 %: smaller passive moments at 100 deg;
#  - gait2392 (Thelen2003): its KshapeActive 0.5, KshapePassive 4,
#    FmaxMuscleStrain 0.6, FmaxTendonStrain 0.033, Af 0.3, Flen 1.8 are the
#    paper law's own constants: the same numbers.
# Plausibility: no NaN; in hip extension (-20 deg) the stretched flexors give
# a positive (flexing) passive moment; peak active extension moment of all
# hip muscles 50-600 N m (adults: ~150-300 N m).  Skipped without ../shared.
. "$TESTDIR/../lib.sh"
ref=$SHARED/reference/opensim
[ -d "$ref" ] || skip "no ../shared/reference/opensim"
run() {  # model tag: imports, writes tag.tsv (curves) and tag_p.tsv (paper law)
	mkmodel -i "$ref/$1" -o "$2.msk" 2> err.txt || die "$1: $(cat err.txt)"
	grep -v '^curves\{0,1\} ' "$2.msk" > "$2_p.msk"
	n=$(grep -c '^curves ' "$2.msk"); [ "$n" -gt 0 ] || die "$1: no curves records"
	for v in "" _p; do
		isometric -m "./$2$v.msk" -j hip_flexion_r -r -20:100:30 -a 0 -p knee_angle_r=0 > "$2${v}_pas.tsv" 2> err.txt || die "$1$v passive: $(cat err.txt)"
		isometric -m "./$2$v.msk" -j hip_flexion_r -r -20:100:30 -a 1 -p knee_angle_r=0 > "$2${v}_act.tsv" 2> err.txt || die "$1$v active: $(cat err.txt)"
		! grep -qi nan "$2${v}_pas.tsv" "$2${v}_act.tsv" || die "$1$v: NaN in the isometric table"
	done
	pass "$1: $n muscles with their own curves, isometric tables without NaN"
}
at() { awk -F'\t' -v x="$2" -v c="$3" '!/^#/ && $1 == x { print $c }' "$1"; }
run Arnold2010_pelvisFixed.osim arnold
run Rajagopal2016.osim raja
run gait2392_thelen2003muscle.osim g2392

c=$(at arnold_pas.tsv 70 2) p=$(at arnold_p_pas.tsv 70 2)
awk -v c="$c" -v p="$p" 'BEGIN { exit !(c < 0 && p < 0 && c < 1.3 * p) }' \
	|| die "Arnold passive hip moment at 70 deg: curves $c, paper law $p N m; want both < 0 and |curves| > 1.3 |paper|"
pass "Arnold passive hip moment at 70 deg: Schutte curves $c N m vs paper law $p N m (stiffer passive curve)"
c=$(at raja_pas.tsv 100 2) p=$(at raja_p_pas.tsv 100 2)
awk -v c="$c" -v p="$p" 'BEGIN { exit !(c < 0 && p < 0 && c > 0.8 * p) }' \
	|| die "Rajagopal passive hip moment at 100 deg: curves $c, paper law $p N m; want both < 0 and |curves| < 0.8 |paper|"
pass "Rajagopal passive hip moment at 100 deg: Millard curves $c N m vs paper law $p N m (softer passive curve)"
for f in arnold raja g2392; do
	v=$(at ${f}_pas.tsv -20 2)
	awk -v v="$v" 'BEGIN { exit !(v > 0 && v < 50) }' || die "$f: passive moment at -20 deg $v N m, want 0..50 (flexors stretched)"
	pk=$(awk -F'\t' '!/^#/ { if ($2 < m) m = $2 } END { print m }' ${f}_act.tsv)
	awk -v v="$pk" 'BEGIN { exit !(v < -50 && v > -600) }' || die "$f: peak active extension moment $pk N m, want -600..-50"
	pass "$f: passive moment at -20 deg $v N m (flexing), peak moment $pk N m"
done
for k in pas act; do
	awk -F'\t' '!/^#/' g2392_$k.tsv > a.txt; awk -F'\t' '!/^#/' g2392_p_$k.tsv > b.txt
	cmp -s a.txt b.txt || die "gait2392 ($k): the Thelen curves with the paper's constants differ from the paper law"
done
pass "gait2392: Thelen2003 with the paper law's constants gives the same tables"
