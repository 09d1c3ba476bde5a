# SPDX-License-Identifier: BSD-2-Clause
# Bands: N offset copies give mean + mean offset and the sample SD of the
# (numbers are printed with %.10g: tolerances of 1e-7 deg are the print resolution)
# offsets; several cycles of one file; -b next to a report.
. "$TESTDIR/../lib.sh"
for c in -1.5 0 0.5 2 3; do
	awk -v OFMT=%.15g -v c=$c 'BEGIN { pi = atan2(0, -1); print "# cycle[%]\thip_flexion_r[deg]\tknee_angle_r[deg]\tankle_angle_r[deg]"
		for (k = 0; k <= 100; k++) { x = 2 * pi * k / 100; printf "%d\t%.15g\t%.15g\t%.15g\n", k, 20 * sin(x) + c, 30 - 30 * cos(x) + 2 * c, 5 * sin(2 * x) } }' > "s$c.tsv"
done
gaitfit s-1.5.tsv s0.tsv s0.5.tsv s2.tsv s3.tsv > band.tsv || die "band run failed"
[ "$(grep -vc '^#' band.tsv)" -eq 101 ] || die "band rows"; pass "101 band rows"
sd=$(awk -v OFMT=%.15g 'BEGIN { print sqrt(12.3 / 4) }')
col band.tsv hip_flexion_r.sd | sort -u | awk -v OFMT=%.15g -v s=$sd '{ d = $1 - s; if (d < 0) d = -d; if (d > 1e-9) bad = 1 } END { exit bad }' || die "hip SD"
pass "hip SD = sqrt(12.3/4) everywhere"
near "$(col band.tsv knee_angle_r.sd | head -1)" "$(awk -v OFMT=%.15g -v s=$sd 'BEGIN { print 2 * s }')" 1e-7 "knee SD = 2 sqrt(12.3/4)"
near "$(col band.tsv hip_flexion_r | sed -n 26p)" 20.8 1e-7 "hip mean at 25 % = 20 + 0.8"
near "$(col band.tsv hip_flexion_r.lo | sed -n 26p)" "$(awk -v OFMT=%.15g -v s=$sd 'BEGIN { print 20.8 - s }')" 1e-7 "lo = mean - SD"
near "$(gaitfit -D 2 s*.tsv | col /dev/stdin hip_flexion_r.hi | sed -n 26p)" "$(awk -v OFMT=%.15g -v s=$sd 'BEGIN { print 20.8 + 2 * s }')" 1e-7 "-k 2: hi = mean + 2 SD"
# the band of the cycles is itself a reference: its mean column is the joint name
gaitfit -f band.tsv s0.5.tsv > rep.tsv || die "band as reference"
near "$(awk -v OFMT=%.15g '$1 == "hip_flexion_r" { print $2 }' rep.tsv)" 0.3 1e-7 "report against the band mean: RMSE 0.3"
# -b beside a report, pooled over 5 files
gaitfit -f s0.tsv -b b.tsv s-1.5.tsv s0.tsv s0.5.tsv s2.tsv s3.tsv > rep.tsv || die "-b run failed"
same_data b.tsv band.tsv || die "-b band differs"; pass "-b writes the same band"
near "$(awk -v OFMT=%.15g '$1 == "hip_flexion_r" { print $2 }' rep.tsv)" "$(awk -v OFMT=%.15g 'BEGIN { print sqrt((2.25 + 0 + 0.25 + 4 + 9) / 5) }')" 1e-7 "pooled RMSE over 5 files"
near "$(awk -v OFMT=%.15g '$1 == "hip_flexion_r" { print $7 }' rep.tsv)" 5 0 "n_cycles 5"
# three cycles of one time table with cycle-to-cycle offsets 0, 1, 2 deg
awk -v OFMT=%.15g 'BEGIN { pi = atan2(0, -1); print "# time[s]\thip_flexion_r[deg]\tknee_angle_r[deg]\tankle_angle_r[deg]"
	for (i = 0; i <= 400; i++) { t = i / 100; c = int(t); printf "%.15g\t%.15g\t%.15g\t%.15g\n", t, 20 * sin(2 * pi * t), 0, 0 } }' > w.tsv
gaitfit -e 0,1,2,3 w.tsv > wb.tsv || die "cycles band"
near "$(col wb.tsv hip_flexion_r.sd | sed -n 26p)" 0 1e-7 "identical cycles: SD 0"
near "$(col wb.tsv hip_flexion_r | sed -n 26p)" 20 1e-6 "cycle mean at 25 % = 20 sin(pi/2)"
