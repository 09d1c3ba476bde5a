# SPDX-License-Identifier: BSD-2-Clause
# The exported .osim loaded by OpenSim itself (OpenSim 4.6 from PyPI's
# opensim wheel, in build/venv-opensim: mk/opensim.sh; skipped when it cannot
# be installed):
# 1. the default model as exported (mkmodel -x default): OpenSim builds its
#    system; its counts of bodies, joints, coordinates, muscles, forces,
#    markers and contact geometry are the model's;
# 2. the default model with OpenSim's wrapping rule (model.tsv
#    wrap_segments first, the rule OpenSim has): OpenSim's moment arms
#    (Muscle::computeMomentArm) of every right-leg muscle about the knee,
#    ankle and hip flexion on the exported file against msk's (momentarm)
#    on the same model;
# 3. contact: the default model lowered 5 cm (ground_pelvis), so the foot
#    spheres sink into the floor: OpenSim's SmoothSphereHalfSpaceForce on
#    each sphere is msk's closed form (msk_contact.h) at the indentation
#    OpenSim reports, upward, with no friction (no slip);
# 4. Arnold 2010 (../shared; skipped without it): OpenSim's knee moment arms
#    on msk's import-then-export against OpenSim's on the original file.
. "$TESTDIR/../lib.sh"
[ "${MSK_SAN:-0}" = 1 ] && skip "OpenSim runs in Python: tested in the plain build's pass"
opensim_python
ma() { "$PY" "$TESTDIR/osim_ma.py" "$@"; }

# 1
mkmodel -q -x default.osim default || die "export"
ma default.osim knee_angle_r 0:0:1 bflh_r > os.tsv 2> err.txt || die "OpenSim cannot load default.osim: $(tail -3 err.txt)"
got=$(sed -n 's/^## counts\t//p' os.tsv)
# bodies 14, joints 14, coordinates 23, muscles 90, forces 90 + 20 ligaments + 12 contact + 14 passive moments + 14 stops, markers 39, geometry 12 + floor
[ "$got" = "14 14 23 90 150 39 13" ] || die "OpenSim's counts of default.osim: $got"
pass "OpenSim 4.6 loads default.osim: 14 bodies, 14 joints, 23 coordinates, 90 muscles, 150 forces, 39 markers, 13 contact geometries"

# 2
cp -r "$MSK_SHAREDIR/models/default" first
sed 's/^wrap_segments	all/wrap_segments	first/' "$MSK_SHAREDIR/models/default/model.tsv" > first/model.tsv
grep -q '^wrap_segments	first' first/model.tsv || die "model.tsv has no wrap_segments line"
mkmodel -q -o first.msk ./first && mkmodel -q -x first.osim ./first || die "first: build or export"
# the right-leg muscles (not the patellar-tendon placeholder); addmagMid_r left out: its femoral point
# lies on its wrap ellipsoid, where OpenSim's length is NaN (../shared/reference/opensim-results/README.md)
M=$(mkmodel -s -n ./first.msk | awk -F'\t' '!/^#/ && $2 == "r" && $10 == 0 && $1 != "addmagMid_r" { printf "%s%s", s, $1; s = "," }')
[ "$(echo "$M" | tr ',' '\n' | wc -l)" -eq 43 ] || die "right-leg muscles: $M"
: > all.txt
for cr in knee_angle_r:0:120:15 ankle_angle_r:-40:30:10 hip_flexion_r:-30:120:15; do
	c=${cr%%:*} r=${cr#*:}
	momentarm -m ./first.msk -j "$c" -r "$r" -M "$M" -p hip_adduction_r=5,subtalar_angle_r=5 2>/dev/null | grep -v '^##' > msk.tsv || die "momentarm $c"
	ma first.osim "$c" "$r" "$M" hip_adduction_r=5,subtalar_angle_r=5 2> err.txt | grep -v '^##' > os.tsv || die "OpenSim $c: $(tail -3 err.txt)"
	[ "$(wc -l < msk.tsv)" -eq "$(wc -l < os.tsv)" ] && [ "$(wc -l < os.tsv)" -gt 5 ] || die "$c: row counts"
	# pairs where the muscle crosses the coordinate (msk's moment arm not 0: OpenSim's moment-arm
	# solver gives a constant -0.06 cm to the gastrocnemii about the hip, which they do not cross)
	paste msk.tsv os.tsv | awk -F'\t' -v c="$c" 'NR == 1 { n = NF / 2; for (i = 2; i <= n; i++) h[i] = $i; next }
		{ for (i = 2; i <= n; i++) if ($i > 1e-6 || $i < -1e-6) { d = $i - $(i + n); if (d < 0) d = -d; print d, c, h[i], $1 } }' >> all.txt
done
set -- $(sort -g all.txt | awk '{ v[NR] = $1; l[NR] = $0 } END { printf "%d %.6f %.6f %s\n", NR, v[int(0.95 * NR)], v[NR], l[NR] }')
[ "$1" -gt 300 ] || die "only $1 moment arms compared"
near "$2" 0 0.001 "$1 moment arms (43 right-leg muscles x knee, ankle, hip flexion): 95 % within 0.001 cm of OpenSim's on the exported file [cm]"
near "$3" 0 0.05 "... and all within 0.05 cm (largest: $5 $6 at $7 deg) [cm]"

# 3
cp -r "$MSK_SHAREDIR/models/default" low
awk -F'\t' -v OFS='\t' '$1 == "ground_pelvis" { $6 = $6 - 0.05 } { print }' "$MSK_SHAREDIR/models/default/joints.tsv" > low/joints.tsv
mkmodel -q -x low.osim ./low || die "low: export"
"$PY" "$TESTDIR/osim_contact.py" low.osim > c.tsv 2> err.txt || die "OpenSim contact: $(tail -3 err.txt)"
par=$(awk -F'\t' '!/^#/ && $1 == "s1_r" { print $7, $8 }' "$MSK_SHAREDIR/models/default/contact.tsv")
set -- $(awk -F'\t' -v E="${par% *}" -v c="${par#* }" '!/^#/ { d = $3 - $4; k = E ^ (2 / 3) / 2
	fh = 4 / 3 * k * sqrt($3 * k) * (d * d + 1e-5) ^ 0.75 * (0.5 + 0.5 * (1 - 2 / (exp(2 * 300 * d) + 1)))
	fhc = fh * (0.5 + 0.5 * (1 - 2 / (exp(2 * 50 * 2 / (3 * c)) + 1)))
	r = ($6 - fhc) / fhc; if (r < 0) r = -r; if (r > w) w = r; n++; if (d > dm) dm = d
	t = $5 < 0 ? -$5 : $5; if ($7 > t) t = $7; if (-$7 > t) t = -$7; if (t > ft) ft = t }
	END { printf "%d %.3g %.4f %.3g\n", n, w, dm, ft }' c.tsv)
[ "$1" -eq 12 ] || die "OpenSim sees $1 contact forces, want 12"
near "$2" 0 1e-6 "12 foot spheres $3 m deep: OpenSim's normal force = msk's closed form (relative difference)"
near "$4" 0 1e-6 "... and no friction force without slip [N]"

# 4
osim="$SHARED/reference/opensim/Arnold2010_pelvisFixed.osim"
[ -f "$osim" ] || { echo "skipped: Arnold 2010 part (no ../shared/reference)"; exit 0; }
mkmodel -q -i "$osim" -x arnold4.osim || die "Arnold: import and export"
mkmodel -q -i "$osim" -o arnold.msk || die "Arnold import"
K=$(momentarm -m ./arnold.msk -j knee_angle_r -r 60:60:1 2>/dev/null | awk -F'\t' '/^# / { for (i = 2; i <= NF; i++) { h = $i; sub(/\[.*/, "", h); if (h ~ /_r$/) { printf "%s%s", s, h; s = "," } } }')
[ "$(echo "$K" | tr ',' '\n' | wc -l)" -ge 10 ] || die "knee muscles of Arnold: $K"
ma "$osim" knee_angle_r 0:120:5 "$K" hip_flexion_r=0,ankle_angle_r=0 2>/dev/null | grep -v '^##' > a.tsv || die "OpenSim on the original"
ma arnold4.osim knee_angle_r 0:120:5 "$K" hip_flexion_r=0,ankle_angle_r=0 2> err.txt | grep -v '^##' > b.tsv || die "OpenSim on the export: $(tail -3 err.txt)"
w=$(paste a.tsv b.tsv | awk -F'\t' 'NR == 1 { n = NF / 2; next } { for (i = 2; i <= n; i++) { d = $i - $(i + n); if (d < 0) d = -d; if (d > w) w = d } } END { printf "%.6f", w }')
near "$w" 0 0.001 "Arnold 2010, $(echo "$K" | tr ',' '\n' | wc -l) right knee muscles 0-120 deg: OpenSim on msk's export vs OpenSim on the original [cm]"
exit 0
