# SPDX-License-Identifier: BSD-2-Clause
# options.sh -- momentarm: option handling, -S lengths vs moment arms, -p, errors,
# range clipping, /dev/full, atomic -o.
. "$TESTDIR/../lib.sh"
momentarm -h > h.txt || die "-h"
grep -q "^usage: momentarm" h.txt && grep -q "example" h.txt || die "-h text"
pass "-h prints usage and an example, exit 0"
momentarm -V | grep -q "^momentarm (msk)" || die "-V"
pass "-V"
expect_fail 2 "usage:" momentarm -x
expect_fail 2 "-j COORD" momentarm
expect_fail 2 "usage:" momentarm -j knee_angle_r extra
expect_fail 2 "-A takes no -j" momentarm -A -j knee_angle_r
expect_fail 1 "unknown coordinate 'knee_r'" momentarm -j knee_r
expect_fail 1 "unknown muscle, ligament or group 'nosuch_r'" momentarm -j knee_angle_r -M bflh_r,nosuch_r
expect_fail 1 "follows 'knee_angle_r'" momentarm -j patellofemoral_r_tx
expect_fail 1 "unknown coordinate 'nosuch'" momentarm -j knee_angle_r -p nosuch=3
expect_fail 2 "bad number 'x'" momentarm -j knee_angle_r -p hip_flexion_r=x
expect_fail 2 "expected LO:HI" momentarm -j knee_angle_r -r 10
expect_fail 2 "empty range" momentarm -j knee_angle_r -r 50:10
expect_fail 2 "empty range" momentarm -j knee_angle_r -r 10:50:0
expect_fail 1 "nothing left of the range" momentarm -j knee_angle_r -r 130:140
# outside the limits: warn, clip, keep the grid
momentarm -j knee_angle_r -r -10:130:5 -M bfsh_r > clip.tsv 2> err.txt || die "clipped range failed"
grep -q "warning: range -10:130 is outside knee_angle_r's limits 0:120; clipped to 0:120" err.txt || die "clip warning: $(cat err.txt)"
[ "$(col clip.tsv knee_angle_r | head -1)" = 0 ] && [ "$(col clip.tsv knee_angle_r | tail -1)" = 120 ] || die "clipped grid"
[ "$(col clip.tsv knee_angle_r | wc -l)" -eq 25 ] || die "clipped rows"
pass "range beyond the limits: warning, clipped to 0:120 on the 5 deg grid"
# -S: r ~ -dL/dq from the printed lengths (central difference over 2 deg, cm/deg -> cm/rad)
momentarm -j knee_angle_r -r 20:80:1 -M bfsh_r,semimem_r,vaslat_r -S > L.tsv || die "-S"
for mu in bfsh_r semimem_r vaslat_r; do
	col L.tsv $mu > r.txt; col L.tsv $mu.length > l.txt
	paste r.txt l.txt | awk -v mu=$mu 'BEGIN { pi = 3.14159265358979 } { r[NR] = $1; l[NR] = $2 }
		END { w = 0; for (k = 2; k < NR; k++) { fd = -(l[k+1] - l[k-1]) / (2 * pi / 180); d = fd - r[k]; if (d < 0) d = -d; if (d > w) w = d }
		      if (w > 0.01) { print mu ": worst |fd - r| " w " cm"; exit 1 } }' || die "-L lengths inconsistent with r for $mu"
	pass "-S: $mu moment arm = -dL/dq of the printed lengths within 0.01 cm"
done
# -p changes a two-joint muscle, not a one-joint one
momentarm -j knee_angle_r -r 40:40 -M semiten_r,bfsh_r -S > p0.tsv && momentarm -j knee_angle_r -r 40:40 -M semiten_r,bfsh_r -S -p hip_flexion_r=60 > p60.tsv || die "-p"
awk -v a="$(col p0.tsv semiten_r.length)" -v b="$(col p60.tsv semiten_r.length)" 'BEGIN { exit !(b - a > 3) }' || die "semiten length did not grow with hip flexion"
near "$(col p60.tsv bfsh_r.length)" "$(col p0.tsv bfsh_r.length)" 1e-9 "-p hip_flexion_r=60 leaves bfsh_r unchanged"
pass "-p hip_flexion_r=60 lengthens semiten_r by > 3 cm"
# -A: long table over every free coordinate
momentarm -A > all.tsv || die "-A"
[ "$(awk -F'\t' '!/^#/ { print $3 }' all.tsv | sort -u | wc -l)" -eq 88 ] || die "-A: not 88 muscles"
pass "-A covers the 88 muscles"
# /dev/full and atomic -o
# never "-o /dev/full": run as root, msk_afile's rename would replace the device node
expect_fail 1 "nodir" momentarm -j knee_angle_r -M bfsh_r -o nodir/out.tsv
momentarm -j knee_angle_r -M bfsh_r > /dev/full 2> err.txt && die "stdout /dev/full: exit 0"
grep -q "write error" err.txt || die "stdout /dev/full: $(cat err.txt)"
pass "stdout on /dev/full: exit 1, write error"
echo keep > out.tsv
momentarm -j knee_angle_r -M nosuch_r -o out.tsv 2> /dev/null && die "bad -M succeeded"
[ "$(cat out.tsv)" = keep ] || die "-o overwritten by a failed run"
momentarm -j knee_angle_r -r 0:10:5 -M bfsh_r -o out.tsv || die "-o"
[ "$(col out.tsv knee_angle_r | wc -l)" -eq 3 ] || die "-o content"
[ "$(ls | grep -c 'out.tsv.')" -eq 0 ] || die "temporary file left: $(ls)"
pass "-o: a failed run keeps the old file, a good one replaces it, no temporary left"
# -D (r = -dL/dq) equals the default (moment of a unit tension at the path
# points) for a path without wrap surfaces: sartorius, 5 fixed points
momentarm -j knee_angle_r -r 0:120:5 -M sart_r > ma.tsv || die "momentarm"
momentarm -D -j knee_angle_r -r 0:120:5 -M sart_r > dl.tsv || die "momentarm -D"
worst=$(paste ma.tsv dl.tsv | awk '!/^#/ { d = $2 - $4; if (d < 0) d = -d; if (d > m) m = d } END { printf "%.8f", m }')
# (-D: h = 0.5 deg across the C2 knee splines: error O(h^2 x jump of L'''), ~5e-6 m)
near "$worst" 0 1e-3 "sart_r: -D and the default agree (no wrap) [cm]"
# over an OpenSim-style ellipsoid they differ, but by less than the 1.3 mm
# found on Arnold's hamstrings
momentarm -j knee_angle_r -r 0:120:5 -M bflh_r > ma.tsv && momentarm -D -j knee_angle_r -r 0:120:5 -M bflh_r > dl.tsv || die "momentarm bflh"
worst=$(paste ma.tsv dl.tsv | awk '!/^#/ { d = $2 - $4; if (d < 0) d = -d; if (d > m) m = d } END { printf "%.8f", m }')
awk -v w="$worst" 'BEGIN { exit !(w < 0.13) }' || die "bflh_r: -D vs default differ by $worst cm"
pass "bflh_r: -D vs default differ by $worst cm (< 0.13)"
