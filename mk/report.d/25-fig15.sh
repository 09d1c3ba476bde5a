#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# The paper's hip flexion experiment (Fig. 15): the Table 7 hip-flexion group
# of the right leg excited for 1 s by fesgen's default train, pelvis fixed;
# peak hip flexion against the paper's 73 deg, and a plot of the angles and
# the muscle forces against time.
B=${MSK_BIN:?}
d=report/fig15
mkdir -p "$d"
echo "== Fig. 15: hip flexion by FES of the hip-flexion group (fesgen -g hip-flexion | simulate) =="
mus="addbrev_r,addlong_r,glmed1_r,iliacus_r,pect_r,psoas_r,recfem_r,sart_r,tfl_r"
sel="hip_flexion_r,knee_angle_r,ankle_angle_r"
for m in $(echo "$mus" | tr , ' '); do sel="$sel,$m.force,$m.activation"; done
if ! "$B/fesgen" -g hip-flexion | "$B/simulate" -m default -s "$sel" > "$d/run.tsv" 2> "$d/run.err"; then
	echo "  simulate failed: $(tail -1 "$d/run.err")"; exit 0
fi
awk -F'\t' '
	/^# / { for (i = 1; i <= NF; i++) { h = $i; sub(/^# /, "", h); sub(/\[.*/, "", h); c[h] = i }; next }
	/^#/ { next }
	{ v = $c["hip_flexion_r"]; if (v > m) { m = v; t = $1 } }
	END { printf "  peak hip flexion %.1f deg at %.2f s (paper, Fig. 15: about 73 deg within 1 s)\n", m, t }' "$d/run.tsv"
command -v gnuplot > /dev/null || { echo "  (no gnuplot: no plot)"; exit 0; }
grep -v '^#' "$d/run.tsv" > "$d/run.dat"
hdr=$(grep '^# ' "$d/run.tsv" | sed 's/^# //')
col() { echo "$hdr" | tr '\t' '\n' | grep -n "^$1" | head -1 | cut -d: -f1; }
plot=""
for m in $(echo "$mus" | tr , ' '); do
	k=$(col "$m.force"); [ -n "$k" ] && plot="$plot${plot:+, }'$d/run.dat' u 1:$k w l t '${m%_r}'"
done
for term in "pngcairo size 900,700 font ',10'" "svg size 900,700"; do
	ext=png; case $term in svg*) ext=svg ;; esac
	gnuplot <<GP
set terminal $term
set output '$d/fig15_hip_flexion.$ext'
set multiplot layout 2,1 title 'Fig. 15: FES of the hip-flexion group (Table 7), 1 s, pelvis fixed'
set grid
set xlabel 'time [s]'
set ylabel 'angle [deg]'
set key outside right
plot '$d/run.dat' u 1:$(col hip_flexion_r) w l lw 2 t 'hip flexion', '' u 1:$(col knee_angle_r) w l t 'knee flexion', '' u 1:$(col ankle_angle_r) w l t 'ankle dorsiflexion', 73 w l dt 2 t 'paper: 73 deg'
set ylabel 'tendon force [N]'
plot $plot
unset multiplot
GP
done
echo "  plot: $d/fig15_hip_flexion.png (.svg), data: $d/run.tsv"
