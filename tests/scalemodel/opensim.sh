# SPDX-License-Identifier: BSD-2-Clause
# scalemodel's marker placement against OpenSim 4.6's own (PyPI's opensim
# wheel in build/venv-opensim: mk/opensim.sh) on the Hamner pipeline
# (../shared/reference/opensim/hamner_pipeline, Setup_Scale.xml's
# MarkerPlacer: static trial averaged over 0.5..4.5 s, 44 marker and 19
# coordinate tasks).  osim_place.py does what OpenSim's MarkerPlacer does,
# with the accuracy of its static IK given:
# 1. at the Assembler's default 1e-4, which MarkerPlacer uses, it gives
#    OpenSim's registered model (so the replica is OpenSim's placement);
# 2. solved to 1e-8 it gives scalemodel's placed markers: the 2.8 mm between
#    scalemodel's and OpenSim's registered markers (tests/scalemodel/
#    hamner.sh) is OpenSim's static pose stopping short.  With the
#    coordinate tasks weighted 2 W (msk before issue 17) the largest
#    difference was 0.019 mm.
# Skipped without ../shared, without the wheel, and in the sanitizer build.
. "$TESTDIR/../lib.sh"
[ "${MSK_SAN:-0}" = 1 ] && skip "OpenSim runs in Python: tested in the plain build's pass"
H=$SHARED/reference/opensim/hamner_pipeline
[ -f "$H/Setup_Scale.xml" ] || skip "no $H"
opensim_python
awk '/<MarkerPlacer/ { q = 1 } q && /<IKTaskSet/ { p = 1 } p { print } /<\/IKTaskSet>/ { p = 0 }' "$H/Setup_Scale.xml" > tasks.xml
[ "$(grep -c '<IKCoordinateTask' tasks.xml)" -eq 19 ] || die "MarkerPlacer's IKTaskSet: $(grep -c '<IKCoordinateTask' tasks.xml) coordinate tasks, 19 expected"
grep -q '<time_range>  *0.50*  *4.50* *</time_range>' "$H/Setup_Scale.xml" || die "Setup_Scale.xml: placement time range is not 0.5..4.5"
place() { "$PY" "$TESTDIR/osim_place.py" "$H/outputReference/subject02_scaled.osim" "$H/subject02_static.trc" 0.5 4.5 tasks.xml "$1" 2>err.txt || die "OpenSim placement: $(tail -3 err.txt)"; }
place 1e-4 > os4.tsv
place 1e-8 > os8.tsv
scalemodel -q -m "$H/FullBodyModel_Hamner2010_v2_0.osim" -s "$H/Setup_Scale.xml" -o subj.msk 2>err.txt || die "scalemodel: $(cat err.txt)"
mkmodel -q -i "$H/outputReference/subject02_registered.osim" -o os_reg.msk 2>/dev/null || die "import registered"
# distance of each placed marker (the .msk marker lines: name body x y z) from the OpenSim replica's
mdist() {
	awk -F'\t' 'FNR == NR { x[$1] = $3; y[$1] = $4; z[$1] = $5; b[$1] = $2; next }
	{ split($0, f, /[ \t]+/) } f[1] == "marker" && (f[2] in x) { if (f[3] != b[f[2]]) bad++
		d = sqrt((f[4] - x[f[2]])^2 + (f[5] - y[f[2]])^2 + (f[6] - z[f[2]])^2); s += d; n++; if (d > w) { w = d; wn = f[2] } }
	END { printf "%d %d %.3g %.3g %s\n", n, bad + 0, s / n, w, wn }' "$1" "$2"
}
set -- $(mdist os4.tsv os_reg.msk)
[ "$1" -eq 46 ] && [ "$2" -eq 0 ] || die "registered model: $1 markers compared (46 expected), $2 on another body"
near "$4" 0 1e-5 "OpenSim's placement replayed at its accuracy 1e-4 gives its registered model: 46 markers, largest distance [m] ($5)"
set -- $(mdist os8.tsv subj.msk)
[ "$1" -ge 46 ] && [ "$2" -eq 0 ] || die "scalemodel: $1 markers compared, $2 on another body"
near "$4" 0 5e-6 "OpenSim's placement solved to accuracy 1e-8 gives scalemodel's: $1 markers, largest distance [m] ($5; mean $3)"
set -- $(mdist os8.tsv os_reg.msk)
awk -v w="$4" 'BEGIN { exit !(w > 1e-3) }' || die "OpenSim's registered markers within 1 mm of its converged placement ($4 m): markerik(1)'s account of the chain is gone"
pass "OpenSim's registered markers are up to $4 m ($5) from its own converged placement"
