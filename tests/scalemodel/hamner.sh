# SPDX-License-Identifier: BSD-2-Clause
# OpenSim's own pipeline on a running subject (../shared/reference/opensim/
# hamner_pipeline, read its README): scalemodel with OpenSim's ScaleTool
# set-up against OpenSim's scaled and registered models, then markerik on the
# running trial against OpenSim's IK.  Skipped without ../shared.
. "$TESTDIR/../lib.sh"
H=$SHARED/reference/opensim/hamner_pipeline
[ -f "$H/Setup_Scale.xml" ] || skip "no $H"
ref=$H/outputReference
# 1. scaling: factors and masses within 0.5 % of OpenSim's scaled model
scalemodel -q -m "$H/FullBodyModel_Hamner2010_v2_0.osim" -s "$H/Setup_Scale.xml" -f fac.tsv -o subj.msk 2>err.txt \
	|| die "scalemodel: $(cat err.txt)"
mkmodel -q -i "$ref/subject02_scaled.osim" -o os_scaled.msk 2>/dev/null || die "import scaled"
mkmodel -q -i "$H/FullBodyModel_Hamner2010_v2_0.osim" -o generic.msk 2>/dev/null || die "import generic"
mkmodel -q -i "$ref/subject02_registered.osim" -o os_reg.msk 2>/dev/null || die "import registered"
# body masses
worst=$(awk '$1 == "body" { if (FILENAME == ARGV[1]) a[$2] = $3; else { n++; d = ($3 - a[$2]) / a[$2]; if (d < 0) d = -d; if (d > w) w = d } }
	END { if (n < 20) print "none"; else printf "%.6f\n", w }' os_scaled.msk subj.msk)
near "$worst" 0 0.005 "20 body masses within 0.5 % of OpenSim's scaled model (worst relative difference)"
# scale factors: OpenSim's factor of a body = its scaled COM / generic COM (largest component)
awk '$1 == "body" { if (FILENAME == ARGV[1]) { g[$2] = $4; gy[$2] = $5 } else if (FILENAME == ARGV[2]) { s[$2] = $4; sy[$2] = $5 } }
	FILENAME == ARGV[3] && !/^#/ { if (($1 in gy) && (gy[$1] > 1e-3 || gy[$1] < -1e-3)) { f = sy[$1] / gy[$1]; d = ($2 - f) / f; if (d < 0) d = -d; if (d > w) w = d; n++ } }
	END { printf "%d %.6f\n", n, w }' generic.msk os_scaled.msk fac.tsv > fw.txt
[ "$(cut -d' ' -f1 fw.txt)" -ge 15 ] || die "too few bodies compared: $(cat fw.txt)"
near "$(cut -d' ' -f2 fw.txt)" 0 0.005 "scale factors of $(cut -d' ' -f1 fw.txt) bodies within 0.5 % of OpenSim's (COM ratios of its scaled model)"
# joint frames moved with their bodies: every joint location within 0.5 mm of OpenSim's scaled model
w=$(awk '$1 == "joint" { k = $2; if (FILENAME == ARGV[1]) { for (i = 6; i <= 17; i++) a[k, i] = $i } else { for (i = 6; i <= 8; i++) { d = $i - a[k, i]; if (d < 0) d = -d; if (d > w) w = d }; for (i = 12; i <= 14; i++) { d = $i - a[k, i]; if (d < 0) d = -d; if (d > w) w = d }; n++ } }
	END { printf "%.6f\n", w }' os_scaled.msk subj.msk)
near "$w" 0 0.000001 "joint locations (parent and child side) within 1 um of OpenSim's scaled model"
# the same scaled model written as OpenSim 4 (-o .osim) and imported back: joint frames and masses
# against OpenSim's scaled model as above
scalemodel -q -m "$H/FullBodyModel_Hamner2010_v2_0.osim" -s "$H/Setup_Scale.xml" -o subj.osim 2>err.txt \
	|| die "scalemodel -o subj.osim: $(cat err.txt)"
mkmodel -q -i subj.osim -o subj_osim.msk || die "subj.osim does not import"
w=$(awk '$1 == "joint" { k = $2; if (FILENAME == ARGV[1]) { for (i = 6; i <= 17; i++) a[k, i] = $i } else { for (i = 6; i <= 8; i++) { d = $i - a[k, i]; if (d < 0) d = -d; if (d > w) w = d }; for (i = 12; i <= 14; i++) { d = $i - a[k, i]; if (d < 0) d = -d; if (d > w) w = d }; n++ } }
	END { printf "%.6f\n", w }' os_scaled.msk subj_osim.msk)
near "$w" 0 0.000001 "-o subj.osim imported back: joint locations within 1 um of OpenSim's scaled model"
worst=$(awk '$1 == "body" { if (FILENAME == ARGV[1]) a[$2] = $3; else { n++; d = ($3 - a[$2]) / a[$2]; if (d < 0) d = -d; if (d > w) w = d } }
	END { if (n < 20) print "none"; else printf "%.6f\n", w }' os_scaled.msk subj_osim.msk)
near "$worst" 0 0.005 "-o subj.osim imported back: body masses within 0.5 % of OpenSim's scaled model"
# 2. marker placement: the placed markers within 2 cm of OpenSim's registered ones (mean under 1 cm)
awk '$1 == "marker" { if (FILENAME == ARGV[1]) { x[$2] = $4; y[$2] = $5; z[$2] = $6 } else if ($2 in x) { d = sqrt(($4 - x[$2])^2 + ($5 - y[$2])^2 + ($6 - z[$2])^2); s += d; n++; if (d > w) w = d } }
	END { printf "%d %.5f %.5f\n", n, s / n, w }' os_reg.msk subj.msk > mk.txt
near "$(cut -d' ' -f3 mk.txt)" 0 0.02 "$(cut -d' ' -f1 mk.txt) placed markers: the farthest from OpenSim's registered place"
near "$(cut -d' ' -f2 mk.txt)" 0 0.01 "... and their mean distance"
# 3. IK with OpenSim's registered model: msk's objective is at or below OpenSim's on every frame
markerik -q -m "$ref/subject02_registered.osim" -s "$H/Setup_IK.xml" -t 0:9.967 -o ik_reg.mot -e e_reg.tsv 2>err.txt || die "markerik: $(cat err.txt)"
markerik -q -m "$ref/subject02_registered.osim" -s "$H/Setup_IK.xml" -t 0:9.967 -i "$ref/ResultsIK/subject02_running_ik.mot" -n 0 \
	-o os.mot -e e_os.tsv 2>err.txt || die "markerik -n 0: $(cat err.txt)"
r=$(paste e_reg.tsv e_os.tsv | awk -F'\t' '!/^#/ { n++; if ($6 <= $13 * (1 + 1e-9)) b++; sm += $2; so += $9 } END { printf "%d %d %.5f %.5f\n", n, b, sm / n, so / n }')
set -- $r
[ "$1" -eq 599 ] || die "599 frames expected, $1"
[ "$2" -eq "$1" ] || die "msk's weighted marker error above OpenSim's in $(($1 - $2)) frames"
pass "IK on OpenSim's registered model: weighted marker error at or below OpenSim's in all $1 frames (mean RMS msk $3 m, OpenSim $4 m)"
awk -v a="$3" -v b="$4" 'BEGIN { exit !(a <= b) }' || die "mean marker RMS $3 above OpenSim's $4"
pass "mean marker RMS no worse than OpenSim's"
# 4. coordinate RMS differences from OpenSim's IK (reported; see the man page: OpenSim's solution
#    stops short of the optimum), and the full chain against IK on OpenSim's registered model
markerik -q -m ./subj.msk -s "$H/Setup_IK.xml" -t 0:9.967 -o ik_chain.mot 2>err.txt || die "markerik chain: $(cat err.txt)"
rmsdiff() {   # A.mot B.mot: per coordinate that moves > 5 deg in B: name rms
	awk 'FNR == 1 { f++ } /^endheader/ { h[f] = FNR + 1; next } h[f] && FNR == h[f] { for (i = 1; i <= NF; i++) c[f, $i] = i; nm[f] = NF; for (i = 1; i <= NF; i++) name[f, i] = $i; next }
	h[f] && FNR > h[f] { r = FNR - h[f]; for (i = 2; i <= NF; i++) v[f, r, name[f, i]] = $i; nr[f] = r }
	END { for (i = 2; i <= nm[2]; i++) { n = name[2, i]; if (!((1, n) in c)) continue; lo = 1e9; hi = -1e9; s = 0; k = 0
		for (r = 1; r <= nr[2] && r <= nr[1]; r++) { b = v[2, r, n]; if (b < lo) lo = b; if (b > hi) hi = b; d = v[1, r, n] - b; s += d * d; k++ }
		if (hi - lo > 5 && n !~ /_t[xyz]$/) printf "%s %.3f\n", n, sqrt(s / k) } }' "$1" "$2"
}
rmsdiff ik_reg.mot "$ref/ResultsIK/subject02_running_ik.mot" > d_os.txt
rmsdiff ik_chain.mot "$ref/ResultsIK/subject02_running_ik.mot" > d_chain_os.txt
rmsdiff ik_chain.mot ik_reg.mot > d_chain.txt
echo "# coordinate RMS difference [deg]: msk IK (OpenSim's registered model) vs OpenSim's IK"; cat d_os.txt
echo "# the full msk chain (scalemodel, then markerik) vs OpenSim's IK"; cat d_chain_os.txt
[ "$(wc -l < d_chain.txt)" -ge 20 ] || die "too few coordinates compared"
w=$(awk '{ if ($2 > w) w = $2 } END { print w }' d_chain.txt)
near "$w" 0 1 "full chain vs IK on OpenSim's registered model: every moving coordinate within 1 deg RMS (worst)"
