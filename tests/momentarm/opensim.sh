# SPDX-License-Identifier: BSD-2-Clause
# The Arnold 2010 file imported with mkmodel -i gives OpenSim 4.6's knee
# moment arms (reference/opensim-results: Muscle::computeMomentArm, hip 0,
# ankle 0, patella coupled).  Needs ../shared beside the clone: skipped
# without it.
. "$TESTDIR/../lib.sh"
osim="$SHARED/reference/opensim/Arnold2010_pelvisFixed.osim"
ref="$SHARED/reference/opensim-results/arnold2010_knee_moment_arms.tsv"
[ -f "$osim" ] && [ -f "$ref" ] || skip "no ../shared/reference (OpenSim comparison)"
mkmodel -q -i "$osim" -o arnold.msk || die "import failed"
momentarm -m ./arnold.msk -j knee_angle_r -r 0:120:1 -M bflh_r,bfsh_r,grac_r,sart_r \
	-p hip_flexion_r=0,hip_adduction_r=0,hip_rotation_r=0,ankle_angle_r=0 > msk.tsv || die "momentarm failed"
for mu in bflh_r bfsh_r grac_r sart_r; do
	col msk.tsv "$mu" > a.txt
	col "$ref" "$mu" > b.txt
	[ "$(wc -l < a.txt)" -eq 121 ] && [ "$(wc -l < b.txt)" -eq 121 ] || die "$mu: row counts"
	worst=$(paste a.txt b.txt | awk '{ d = $1 - $2; if (d < 0) d = -d; if (d > m) { m = d; at = NR - 1 } } END { printf "%.4f %d", m, at }')
	set -- $worst
	near "$1" 0 0.002 "$mu: max |msk - OpenSim| over 0-120 deg (worst at $2 deg)"
done
