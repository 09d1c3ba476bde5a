# SPDX-License-Identifier: BSD-2-Clause
# curves.gp -- msk curves with literature peak points as markers (report step
# mk/report.d/20-validation.sh).  Variables (gnuplot -e):
#   data   TSV, '#' lines ignored: x y1 y2 ... (one msk curve per column)
#   titles space-separated curve titles (one word each, '_' shown as space)
#   pts    TSV: x y source label  (source: paper, arnold, or anything else = experiment)
#   ttl, xl, yl   title and axis labels;  out  output file;  fmt  png or svg
if (fmt eq "svg") { set terminal svg size 800,560 dynamic enhanced font "Sans,12" } \
else { set terminal pngcairo size 800,560 enhanced font "Sans,11" }
set output out
set title ttl noenhanced
set xlabel xl noenhanced
set ylabel yl noenhanced
set grid
set key below noenhanced
set datafile separator "\t"
set datafile commentschars "#"
n = words(titles)
sub(s) = (strstrt(s, "_") > 0) ? s[1:strstrt(s, "_")-1] . " " . sub(s[strstrt(s, "_")+1:]) : s
plot for [i=1:n] data using 1:(column(i+1)) with lines lw 2 title "msk ".sub(word(titles, i)), \
     pts using 1:(strcol(3) eq "paper" ? $2 : NaN) with points pt 7 ps 1.6 lc rgb "black" title "paper's model (peak)", \
     pts using 1:(strcol(3) eq "arnold" ? $2 : NaN) with points pt 5 ps 1.4 lc rgb "red" title "Arnold 2010 (peak)", \
     pts using 1:((strcol(3) ne "paper" && strcol(3) ne "arnold") ? $2 : NaN) with points pt 9 ps 1.4 lc rgb "dark-green" title "experiments (peak)", \
     pts using 1:2:4 with labels offset 0,1 font ",8" notitle
