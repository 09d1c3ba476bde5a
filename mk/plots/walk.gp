# SPDX-License-Identifier: BSD-2-Clause
# walk.gp -- the walking fit (mk/report.d/45-walk.sh): both legs' hip, knee
# and ankle angles (simulated, tracked reference, a shipped cycle's mean +- 1
# SD) and the summed vertical and fore-aft ground reactions (contact vs force
# plates).  Variables: a (cycle, sim hip/knee/ankle r, l, then the
# reference's), g (cycle, Fy sim, Fy plates, Fx sim, Fx plates), br, bl (the
# bands of the right and left leg: cycle, hip mean, sd, knee mean, sd, ankle
# mean, sd), ttl, out, fmt.
if (fmt eq "svg") { set terminal svg size 1400,800 dynamic enhanced font "Sans,12" } \
else { set terminal pngcairo size 1400,800 enhanced font "Sans,11" }
set output out
set datafile separator "\t"
set datafile commentschars "#"
set datafile missing "NaN"
set grid
set xrange [0:100]
set style fill transparent solid 0.25 noborder
set multiplot layout 2,4 title ttl noenhanced
set xlabel "right gait cycle [%]"
set ylabel "deg"
set title "hip flexion r"
plot br using 1:($2-$3):($2+$3) with filledcurves lc rgb "#888888" notitle, a using 1:2 w l lw 2 lc rgb "black" notitle, a using 8:9 w l dt 2 lw 2 lc rgb "red" notitle
set title "knee flexion r"
plot br using 1:($4-$5):($4+$5) with filledcurves lc rgb "#888888" notitle, a using 1:3 w l lw 2 lc rgb "black" notitle, a using 8:10 w l dt 2 lw 2 lc rgb "red" notitle
set title "ankle dorsiflexion r"
plot br using 1:($6-$7):($6+$7) with filledcurves lc rgb "#888888" notitle, a using 1:4 w l lw 2 lc rgb "black" notitle, a using 8:11 w l dt 2 lw 2 lc rgb "red" notitle
set title "vertical ground reaction (both feet)"
set ylabel "N"
plot g using 1:2 w l lw 2 lc rgb "black" title "contact", g using 1:3 w l dt 2 lw 2 lc rgb "red" title "plates"
set ylabel "deg"
set title "hip flexion l"
plot bl using 1:($2-$3):($2+$3) with filledcurves lc rgb "#888888" notitle, a using 1:5 w l lw 2 lc rgb "black" notitle, a using 8:12 w l dt 2 lw 2 lc rgb "red" notitle
set title "knee flexion l"
plot bl using 1:($4-$5):($4+$5) with filledcurves lc rgb "#888888" notitle, a using 1:6 w l lw 2 lc rgb "black" notitle, a using 8:13 w l dt 2 lw 2 lc rgb "red" notitle
set title "ankle dorsiflexion l"
plot bl using 1:($6-$7):($6+$7) with filledcurves lc rgb "#888888" notitle, a using 1:7 w l lw 2 lc rgb "black" notitle, a using 8:14 w l dt 2 lw 2 lc rgb "red" notitle
set title "fore-aft ground reaction (both feet)"
set ylabel "N"
plot g using 1:4 w l lw 2 lc rgb "black" title "contact", g using 1:5 w l dt 2 lw 2 lc rgb "red" title "plates"
unset multiplot
