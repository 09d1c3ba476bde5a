# SPDX-License-Identifier: BSD-2-Clause
# mkmodel -x writes an OpenSim 4 model: the default model exported and
# imported back gives the same moment arms (momentarm, to the last digit
# printed) and the same summary; the Arnold 2010 file imported, exported and
# imported again gives OpenSim 4.6's knee moment arms as the first import
# does (../shared/reference/opensim-results; skipped without ../shared).
# Bad input: an unwritable path and a NaN parameter exit 1 and leave no file;
# what OpenSim cannot hold is listed on stderr.
. "$TESTDIR/../lib.sh"

mkmodel -x default.osim default 2> err.txt || die "export: $(cat err.txt)"
head -2 default.osim | grep -q '<OpenSimDocument Version="40000"' || die "not an OpenSim 4 document: $(head -2 default.osim)"
for el in '<Thelen2003Muscle name="bflh_r"' '<CustomJoint name="walker_knee_r"' '<WeldJoint name="ground_pelvis"' \
	'<CoordinateCouplerConstraint name="patellofemoral_r_tx_coupler"' '<PolynomialFunction' '<SimmSpline' \
	'<WrapCylinder' '<WrapEllipsoid' '<Blankevoort1991Ligament' '<Marker ' \
	'<ContactSphere' '<SmoothSphereHalfSpaceForce' '<ObjectGroup name="hip-flexion_r"'; do
	grep -q "$el" default.osim || die "default.osim has no $el"
done
pass "default.osim: OpenSim 4 document with muscles, joints, couplers, wraps, ligaments, markers, contact, groups"
grep -q "not in OpenSim: .*wrapping of every crossing segment" err.txt && grep -q "not in OpenSim: .*fibre damping" err.txt \
	|| die "stderr does not list what OpenSim cannot hold: $(cat err.txt)"
pass "what OpenSim cannot hold is listed on stderr ($(grep -c 'not in OpenSim' err.txt) lines)"

mkmodel -q -i default.osim -o back.msk || die "re-import failed"
mkmodel -s -n default | grep -v '^## \(mkmodel\|source\)' > s1.txt
mkmodel -s -n ./back.msk | grep -v '^## \(mkmodel\|source\)' > s2.txt
cmp -s s1.txt s2.txt || die "summary differs after the round trip: $(diff s1.txt s2.txt | head -5)"
pass "summary (every muscle's F0, lopt, lts, pennation, lmt_max, points, wraps) equal after export and import"
for cr in hip_flexion_r:-20:110:5 knee_angle_r:0:120:5 ankle_angle_r:-30:25:2.5; do
	c=${cr%%:*} r=${cr#*:}
	momentarm -j $c -r $r -p hip_adduction_r=10,subtalar_angle_r=5 > a.tsv || die "momentarm default"
	momentarm -m ./back.msk -j $c -r $r -p hip_adduction_r=10,subtalar_angle_r=5 > b.tsv || die "momentarm back.msk"
	grep -v '^##' a.tsv > a.dat; grep -v '^##' b.tsv > b.dat
	[ "$(wc -l < a.dat)" -gt 10 ] && [ "$(head -1 a.dat | awk -F'\t' '{ print NF }')" -gt 8 ] || die "$c: too few rows or muscles"
	cmp -s a.dat b.dat || die "$c: moment arms differ after the round trip: $(diff a.dat b.dat | head -3)"
	pass "$c: $(head -1 a.dat | awk -F'\t' '{ print NF - 1 }') muscles' moment arms identical after export and import"
done

osim="$SHARED/reference/opensim/Arnold2010_pelvisFixed.osim"
ref="$SHARED/reference/opensim-results/arnold2010_knee_moment_arms.tsv"
if [ -f "$osim" ] && [ -f "$ref" ]; then
	mkmodel -q -i "$osim" -o arnold.msk || die "Arnold import failed"
	mkmodel -q -i "$osim" -x arnold4.osim || die "Arnold export failed"
	mkmodel -q -i arnold4.osim -o arnold2.msk || die "Arnold re-import failed"
	for mdl in arnold arnold2; do
		momentarm -m ./$mdl.msk -j knee_angle_r -r 0:120:1 -M bflh_r,bfsh_r,grac_r,sart_r \
			-p hip_flexion_r=0,hip_adduction_r=0,hip_rotation_r=0,ankle_angle_r=0 > $mdl.tsv || die "momentarm $mdl"
	done
	grep -v '^##' arnold.tsv > a.dat; grep -v '^##' arnold2.tsv > b.dat
	cmp -s a.dat b.dat || die "Arnold: knee moment arms differ between the first import and import-export-import"
	pass "Arnold 2010: import, export, import gives the first import's knee moment arms"
	for mu in bflh_r bfsh_r grac_r sart_r; do
		col arnold2.tsv "$mu" > a.txt
		col "$ref" "$mu" > b.txt
		[ "$(wc -l < a.txt)" -eq 121 ] && [ "$(wc -l < b.txt)" -eq 121 ] || die "$mu: row counts"
		worst=$(paste a.txt b.txt | awk '{ d = $1 - $2; if (d < 0) d = -d; if (d > m) m = d } END { printf "%.4f", m }')
		near "$worst" 0 0.002 "Arnold 2010 round trip, $mu: max |msk - OpenSim 4.6| over 0-120 deg [cm]"
	done
else
	echo "skipped: Arnold 2010 part (no ../shared/reference)"
fi

# bad input
expect_fail 1 "no/such/dir.osim" mkmodel -q -x no/such/dir.osim default
[ ! -e no/such/dir.osim ] || die "a file was left"
mkmodel -q -o nan.msk default || die "compile"
awk '!done && /^body femur_r / { $3 = "nan"; done = 1 } { print }' nan.msk > nan2.msk
grep -q '^body femur_r nan ' nan2.msk || { head -40 nan.msk | grep '^body' >&2; die "could not plant a NaN mass"; }
expect_fail 1 "nan2.msk:8: bad number" mkmodel -q -x nan.osim ./nan2.msk
[ ! -e nan.osim ] && [ -z "$(ls -A . | grep '\.osim\.' || true)" ] || die "a partial file was left: $(ls)"
pass "NaN parameter: no file, no temporary left"
expect_fail 1 "write" mkmodel -q -x /dev/full default
exit 0
