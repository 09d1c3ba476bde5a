#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# OpenSim models imported with mkmodel -i, and the Arnold 2010 knee moment
# arms beside OpenSim 4.6's (needs ../shared/reference beside the clone).
B=${MSK_BIN:?}
ref=$(cd "$(dirname "$0")/../../.." && pwd)/shared/reference
echo "== OpenSim models imported with mkmodel -i =="
if [ ! -d "$ref/opensim" ]; then echo "  (no ../shared/reference here: skipped)"; exit 0; fi
for f in Arnold2010_pelvisFixed gait2392_thelen2003muscle Rajagopal2016; do
	[ -f "$ref/opensim/$f.osim" ] || continue
	"$B/mkmodel" -i "$ref/opensim/$f.osim" -o "report/$f.msk" 2> "report/$f.import.txt" || { echo "  $f: import failed"; continue; }
	printf '  %s: %s\n' "$f" "$(grep -o 'version.*' "report/$f.import.txt" | head -1)"
	grep 'not mapped' "report/$f.import.txt" | sed 's/^[^:]*: [^:]*: /      /'
done
r="$ref/opensim-results/arnold2010_knee_moment_arms.tsv"
[ -f "$r" ] && [ -f report/Arnold2010_pelvisFixed.msk ] || exit 0
echo
echo "== Arnold 2010 knee flexion moment arms [cm], msk (mkmodel -i) vs OpenSim 4.6 (hip 0, ankle 0) =="
"$B/momentarm" -m report/Arnold2010_pelvisFixed.msk -j knee_angle_r -r 0:120:1 -M bflh_r,bfsh_r,grac_r,sart_r \
	-p hip_flexion_r=0,hip_adduction_r=0,hip_rotation_r=0,ankle_angle_r=0 > report/arnold_knee_moment_arms.tsv
grep -v '^#' report/arnold_knee_moment_arms.tsv > report/.a
grep -v '^#' "$r" > report/.b
paste report/.a report/.b | awk '
	BEGIN { split("bflh_r bfsh_r grac_r sart_r", n, " ") }
	{ for (i = 2; i <= 5; i++) { d = $i - $(i + 5); if (d < 0) d = -d; if (d > m[i]) { m[i] = d; at[i] = $1 } s[i] += d } k++
	  if ($1 % 20 == 0) printf "  %5s deg  %s\n", $1, sprintf("%7.3f %7.3f   %7.3f %7.3f   %7.3f %7.3f   %7.3f %7.3f", $2, $7, $3, $8, $4, $9, $5, $10) }
	END { printf "  (columns: msk OpenSim for bflh_r, bfsh_r, grac_r, sart_r)\n"
	      for (i = 2; i <= 5; i++) printf "  %-7s max |msk - OpenSim| %.4f cm at %s deg, mean %.4f cm\n", n[i - 1], m[i], at[i], s[i] / k }'
rm -f report/.a report/.b
