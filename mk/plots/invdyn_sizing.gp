# SPDX-License-Identifier: BSD-2-Clause
# invdyn_sizing.gp -- torque-speed operating points of an actuator at hip,
# knee and ankle over a gait cycle (from the invdyn -S -O table; report step
# mk/report.d/40-invdyn.sh).  Variables (gnuplot -e): n, out,
# fmt (png or svg).  n: hip, knee, ankle speed [deg/s] and torque [N m], 6 columns
if (fmt eq "svg") { set terminal svg size 1200,420 dynamic enhanced font "Sans,12" } \
else { set terminal pngcairo size 1200,420 enhanced font "Sans,11" }
set output out
set datafile separator "\t"
set datafile commentschars "#"
set grid
set xlabel "speed [deg/s]"
set ylabel "actuator torque [N m]"
set multiplot layout 1,3 title "actuator operating points over the right gait cycle (invdyn -S -a 0.3 -B 75, subject01)" noenhanced
set title "hip_flexion_r" noenhanced
plot n using 1:2 with linespoints pt 7 ps 0.4 lc rgb "#1f77b4" notitle
set title "knee_angle_r" noenhanced
plot n using 3:4 with linespoints pt 7 ps 0.4 lc rgb "#d62728" notitle
set title "ankle_angle_r" noenhanced
plot n using 5:6 with linespoints pt 7 ps 0.4 lc rgb "#2ca02c" notitle
unset multiplot
