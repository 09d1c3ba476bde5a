# SPDX-License-Identifier: BSD-2-Clause
# imu.gp -- the real IMU trial (report step mk/report.d/40-imu.sh): top,
# hip, knee and ankle flexion of both legs over 10.5-17 s; bottom, every
# cycle of each leg against % gait cycle.
# Variables (gnuplot -e): angles (imu2angles output), cr, cl (imu2angles -n
# for the right and left tibia sensors), out, fmt (png or svg).
if (fmt eq "svg") { set terminal svg size 1100,800 dynamic enhanced font "Sans,12" } \
else { set terminal pngcairo size 1100,800 enhanced font "Sans,11" }
set output out
set datafile separator "\t"
set datafile commentschars "#"
set grid
set multiplot layout 2,3 title "OpenSense Xsens walking trial through imu2angles (calibration file, torso heading, bounded angles)" noenhanced
# columns of the angle table: time, knee_r, hip_flexion_r, hip_add_r, hip_rot_r, knee_l, hip_flexion_l, ..., ankle_r, subtalar_r, ankle_l, subtalar_l
names = "hip_flexion knee_angle ankle_angle"
cr_ = "3 2 10"
cl_ = "7 6 12"
set xrange [10.5:17]
do for [j=1:3] {
	set title word(names, j) noenhanced
	set xlabel "time [s]"
	set ylabel "angle [deg]"
	set key top left font ",9"
	plot angles using 1:(column(int(word(cr_, j)))) with lines lw 2 lc rgb "#1f77b4" title "right", \
	     angles using 1:(column(int(word(cl_, j)))) with lines lw 2 lc rgb "#d62728" title "left"
}
set xrange [0:100]
do for [j=1:3] {
	set title word(names, j)." per cycle (all cycles of the trial)" noenhanced
	set xlabel "gait cycle [%]"
	set ylabel "angle [deg]"
	plot cr using 2:(column(int(word(cr_, j)) + 2)) with lines lw 1 lc rgb "#1f77b4" title "right", \
	     cl using 2:(column(int(word(cl_, j)) + 2)) with lines lw 1 lc rgb "#d62728" title "left"
}
unset multiplot
