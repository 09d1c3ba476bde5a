# SPDX-License-Identifier: BSD-2-Clause
# mkmodel -x writes each muscle with its own OpenSim class and curves
# (lib/osim_export.c muscle): a model with one muscle of each imported
# family (curves records added to the default model: thelen, degroote,
# millard, schutte with its four splines) exported and imported back gives
# the same family and every curve parameter, spline knot and muscle
# parameter bit for bit, and msk's own law stays msk's own law; the same
# for the imported Arnold 2010 (Schutte1993Muscle), gait2392
# (Thelen2003Muscle) and Rajagopal 2016 (Millard2012EquilibriumMuscle)
# when ../shared is there.  The report line of the paper's law has its
# numbers.
. "$TESTDIR/../lib.sh"
src="$MSK_SHAREDIR/models/default.msk"
[ -f "$src" ] || skip "no compiled default model"
# the curve and muscle records, numbers re-printed to 17 digits (awk reads them exactly), sorted
recs() { grep '^curve\|^muscle' "$1" | awk '{ for (i = 2; i <= NF; i++) if ($i ~ /^[-+0-9.eE]+$/) $i = sprintf("%.17g", $i) } 1' | sort; }
end=$(grep -n '^end$' "$src" | cut -d: -f1)
awk -v l="$end" 'NR == l {
	print "curves vasint_r thelen 6 0.45 5 0.6 0.04 0.25 1.4"
	print "curves bflh_r degroote 3 0.6 0.049 1.2"
	print "curves recfem_r millard 22 0.4441 0.73 1.8123 0.8616 0.1 0 0.25 5 0 0.15 1.4 0.6 0.9 0 0.7 0.2 2.857 0.75 0.049 28.06 0.6667 0.5"
	print "curves soleus_r schutte 0"
	print "curve soleus_r fl 5 0.4 0 0.7 0.6 1 1 1.3 0.6 1.6 0"
	print "curve soleus_r fpe 4 1 0 1.2 0.1 1.4 0.5 1.6 1.2"
	print "curve soleus_r ft 4 0 0 0.01 0.1 0.02 0.4 0.033 1"
	print "curve soleus_r fv 3 -1 0 0 1 1 1.5"
	print "curves gasmed_r schutte 0"
	print "curve gasmed_r fl 3 0.4 0 1 1 1.6 0"
	print "curve gasmed_r fpe 3 1 0 1.3 0.3 1.6 1"
	print "curve gasmed_r ft 3 0 0 0.02 0.4 0.04 1" } { print }' "$src" > x.msk
# soleus and gasmed: damping and time constants of their own (Schutte's activation constants are derived)
awk '$1 == "muscle" && ($2 == "soleus_r" || $2 == "gasmed_r") { $14 = 0.015; $15 = 0.05; $17 = 0.05 } { print }' x.msk > x2.msk && mv x2.msk x.msk
mkmodel -n ./x.msk 2> err.txt || die "the generated model is refused: $(cat err.txt)"
mkmodel -x x.osim ./x.msk 2> rep.txt || die "export: $(cat rep.txt)"
for el in '<Thelen2003Muscle name="vasint_r"' '<DeGrooteFregly2016Muscle name="bflh_r"' \
	'<Millard2012EquilibriumMuscle name="recfem_r"' '<Schutte1993Muscle_Deprecated name="soleus_r"' \
	'<Schutte1993Muscle_Deprecated name="gasmed_r"' '<Thelen2003Muscle name="vaslat_r"' \
	'<TendonForceLengthCurve name="recfem_r_TendonForceLengthCurve"' '<passive_force_length_curve>'; do
	grep -q "$el" x.osim || die "x.osim has no $el"
done
mkmodel -q -i x.osim -o y.msk || die "re-import"
recs x.msk > a.txt; recs y.msk > b.txt
[ "$(grep -c '^curves' a.txt)" -eq 5 ] && [ "$(grep -c '^curve ' a.txt)" -eq 7 ] && [ "$(grep -c '^muscle' a.txt)" -eq 90 ] \
	|| die "records of x.msk: $(grep -c '^curve' a.txt)"
cmp -s a.txt b.txt || die "curves or muscles differ after export and import: $(diff a.txt b.txt | head -6)"
pass "one muscle per family (thelen, degroote, millard, 2 schutte) and 85 with msk's own law: class, curve parameters, knots and muscle parameters equal after export and import"
grep -q "85 muscles: msk's Hill law (paper eq. 1-3) has no OpenSim class: written as Thelen2003Muscle" rep.txt || die "no report of the paper law: $(cat rep.txt)"
set -- $(sed -n "s/.*at most \([0-9.e-]*\) f0 (passive.*, \([0-9.e-]*\) f0 (tendon.* and \([0-9.e-]*\) (force-velocity.*/\1 \2 \3/p" rep.txt)
[ $# -eq 3 ] || die "the paper law's report has no numbers: $(grep 'paper eq' rep.txt)"
# lib/muscle.c: the C1 blends stay within 0.001 f0 of Thelen's passive and tendon curves;
# Thelen's lengthening slope is twice msk's: 0.14 at v = 0.7 vmax (closed form below)
fv=$(awk 'BEGIN { af = 0.3; fl = 1.8; m = 0; for (i = 0; i <= 700; i++) { v = i / 1000
	k1 = (1 + 1 / af) / (fl - 1); k2 = 2 * k1; d = (1 + k2 * fl * v) / (1 + k2 * v) - (1 + k1 * fl * v) / (1 + k1 * v)
	if (d > m) m = d } printf "%.2g", m }')
near "$1" 0.0009 0.0001 "paper law vs OpenSim's Thelen2003Muscle: passive force-length, reported [f0]"
near "$2" 0.0008 0.0001 "... tendon, reported [f0]"
near "$3" "$fv" 0.005 "... force-velocity multiplier, reported (closed form $fv)"
grep -q "2 muscles: Schutte1993Muscle_Deprecated's activation law" rep.txt || die "no Schutte activation report: $(cat rep.txt)"
pass "Schutte's activation law reported"

for f in Arnold2010_pelvisFixed:schutte:90 gait2392_thelen2003muscle:thelen:92 Rajagopal2016:millard:80; do
	n=${f%%:*} fam=${f#*:}; k=${fam#*:}; fam=${fam%:*}
	osim="$SHARED/reference/opensim/$n.osim"
	[ -f "$osim" ] || { echo "skipped: $n (no ../shared/reference)"; continue; }
	mkmodel -q -i "$osim" -o a.msk && mkmodel -q -i "$osim" -x b.osim && mkmodel -q -i b.osim -o b.msk || die "$n: import, export, import"
	recs a.msk > a.txt; recs b.msk > b.txt
	got=$(awk -v f="$fam" '$1 == "curves" && $3 == f' a.txt | wc -l)
	[ "$got" -eq "$k" ] || die "$n: $got $fam muscles imported, want $k"
	cmp -s a.txt b.txt || die "$n: curves or muscles differ after export and import: $(diff a.txt b.txt | head -4)"
	pass "$n: $k $fam muscles (and the rest): class, every curve parameter and knot equal after export and import ($(grep -c . a.txt) records)"
done
exit 0
