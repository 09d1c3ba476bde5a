# SPDX-License-Identifier: BSD-2-Clause
# walk.gp -- the walking fit (mk/report.d/45-walk.sh): both legs' sagittal
# angles (simulated, tracked reference, shipped normal mean +- 1 SD) and the
# summed vertical and fore-aft ground reactions (contact vs force plates).
# Variables: a (cycle, sim hip/knee/ankle r, l, then the reference's), g
# (cycle, Fy sim, Fy plates, Fx sim, Fx plates), band (gait_normal.tsv), out, fmt.
if (fmt eq "svg") { set terminal svg size 1400,800 dynamic enhanced font "Sans,12" } \
else { set terminal pngcairo size 1400,800 enhanced font "Sans,11" }
set output out
set datafile separator "\t"
set datafile commentschars "#"
set grid
set xrange [0:100]
set style fill transparent solid 0.25 noborder
set multiplot layout 2,4 title "gaitfit -W, subject01 walk1: black simulated, red dashed tracked reference, grey normal mean +- 1 SD" noenhanced
set xlabel "gait cycle [%]"
set ylabel "deg"
set title "hip flexion r"
plot band using 1:($2-$3):($2+$3) with filledcurves lc rgb "#888888" notitle, a using 1:2 w l lw 2 lc rgb "black" notitle, a using 8:9 w l dt 2 lw 2 lc rgb "red" notitle
set title "knee flexion r"
plot band using 1:($8-$9):($8+$9) with filledcurves lc rgb "#888888" notitle, a using 1:3 w l lw 2 lc rgb "black" notitle, a using 8:10 w l dt 2 lw 2 lc rgb "red" notitle
set title "ankle dorsiflexion r"
plot band using 1:($10-$11):($10+$11) with filledcurves lc rgb "#888888" notitle, a using 1:4 w l lw 2 lc rgb "black" notitle, a using 8:11 w l dt 2 lw 2 lc rgb "red" notitle
set title "vertical ground reaction (both feet)"
set ylabel "N"
plot g using 1:2 w l lw 2 lc rgb "black" title "contact", g using 1:3 w l dt 2 lw 2 lc rgb "red" title "plates"
set ylabel "deg"
set title "hip flexion l"
plot a using 1:5 w l lw 2 lc rgb "black" notitle, a using 8:12 w l dt 2 lw 2 lc rgb "red" notitle
set title "knee flexion l"
plot a using 1:6 w l lw 2 lc rgb "black" notitle, a using 8:13 w l dt 2 lw 2 lc rgb "red" notitle
set title "ankle dorsiflexion l"
plot a using 1:7 w l lw 2 lc rgb "black" notitle, a using 8:14 w l dt 2 lw 2 lc rgb "red" notitle
set title "fore-aft ground reaction (both feet)"
set ylabel "N"
plot g using 1:4 w l lw 2 lc rgb "black" title "contact", g using 1:5 w l dt 2 lw 2 lc rgb "red" title "plates"
unset multiplot
