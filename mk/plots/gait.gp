# SPDX-License-Identifier: BSD-2-Clause
# gait.gp -- Figs 18-20 style (report step mk/report.d/30-gait.sh): for each of
# hip, knee and ankle flexion, the reference band (mean +- SD), the reference
# mean and the fitted simulation; below, the absolute error of each joint.
# Variables (gnuplot -e):
#   data  TSV, '#' lines ignored: cycle then, per joint (hip, knee, ankle),
#         mean lo hi fit abserr  (16 columns, degrees)
#   ttl   title;  out  output file;  fmt  png or svg
if (fmt eq "svg") { set terminal svg size 1000,900 dynamic enhanced font "Sans,12" } \
else { set terminal pngcairo size 1000,900 enhanced font "Sans,11" }
set output out
set datafile separator "\t"
set datafile commentschars "#"
set grid
set xrange [0:100]
set multiplot layout 2,3 title ttl noenhanced
names = "hip_flexion knee_flexion ankle_dorsiflexion"
do for [j=1:3] {
	b = 1 + 5 * (j - 1)
	set title word(names, j) noenhanced
	set xlabel "gait cycle [%]"
	set ylabel "angle [deg]"
	set key top left font ",9"
	plot data using 1:(column(b+2)):(column(b+3)) with filledcurves fc rgb "#cccccc" fs solid 0.6 title "reference mean +- SD", \
	     data using 1:(column(b+1)) with lines lw 2 lc rgb "black" title "reference mean", \
	     data using 1:(column(b+4)) with lines lw 2 dt 2 lc rgb "#d62728" title "msk fitted simulation"
}
do for [j=1:3] {
	b = 1 + 5 * (j - 1)
	set title word(names, j)." absolute error" noenhanced
	set xlabel "gait cycle [%]"
	set ylabel "|fit - reference| [deg]"
	set key top left font ",9"
	plot data using 1:(column(b+5)) with lines lw 2 lc rgb "#1f77b4" title "absolute error"
}
unset multiplot
