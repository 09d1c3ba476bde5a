# SPDX-License-Identifier: BSD-2-Clause
# invdyn.gp -- joint moments and powers per kg over the gait cycle (report
# step mk/report.d/40-invdyn.sh), with Winter's (2009) approximate normative
# peak ranges as grey bands at the phases where the peaks occur.
# Variables (gnuplot -e): data (cycle, hip/knee/ankle moment, hip/knee/ankle
# power; default model signs: flexion, knee flexion, dorsiflexion positive),
# out, fmt (png or svg).
if (fmt eq "svg") { set terminal svg size 1200,700 dynamic enhanced font "Sans,12" } \
else { set terminal pngcairo size 1200,700 enhanced font "Sans,11" }
set output out
set datafile separator "\t"
set datafile commentschars "#"
set grid
set xrange [0:100]
set multiplot layout 2,3 title "subject01 walk1, right cycle, default model (invdyn): net moments and powers; grey: Winter (2009) peak ranges, approximate" noenhanced
set xlabel "gait cycle [%]"
set ylabel "moment [N m/kg]"
set style fill transparent solid 0.3 noborder
set title "hip (flexion +)"
set object 1 rect from 0,-1.0 to 20,-0.6 fc rgb "#888888" behind
set object 2 rect from 40,0.5 to 60,0.8 fc rgb "#888888" behind
plot data using 1:2 with lines lw 2 lc rgb "black" notitle
unset object 1; unset object 2
set title "knee (flexion +)"
set object 1 rect from 5,-0.8 to 20,-0.4 fc rgb "#888888" behind
plot data using 1:3 with lines lw 2 lc rgb "black" notitle
unset object 1
set title "ankle (dorsiflexion +)"
set object 1 rect from 40,-1.7 to 60,-1.4 fc rgb "#888888" behind
plot data using 1:4 with lines lw 2 lc rgb "black" notitle
unset object 1
set ylabel "power [W/kg]"
set title "hip power"
plot data using 1:5 with lines lw 2 lc rgb "#1f77b4" notitle
set title "knee power"
set object 1 rect from 50,-1.5 to 70,-0.5 fc rgb "#888888" behind
plot data using 1:6 with lines lw 2 lc rgb "#1f77b4" notitle
unset object 1
set title "ankle power"
set object 1 rect from 45,2.5 to 65,4 fc rgb "#888888" behind
plot data using 1:7 with lines lw 2 lc rgb "#1f77b4" notitle
unset multiplot
