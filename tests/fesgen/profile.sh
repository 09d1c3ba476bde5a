# SPDX-License-Identifier: BSD-2-Clause
# Gait profiles: the shipped normal table, cycles, and the pathological modifiers.
. "$TESTDIR/../lib.sh"
tab="$MSK_SHAREDIR/data/gait_excitation_normal.tsv"
[ "$(grep -vc '^#' "$tab")" -eq 101 ] || die "table rows"; pass "shipped table: 101 rows"
tv() { awk -F'\t' -v p="$1" -v c="$2" '/^# /{ for (i=1;i<=NF;i++) { h=$i; sub(/^# /,"",h); sub(/\[.*/,"",h); if (h==c) k=i }; next } /^#/{next} $1==p { print $k }' "$tab"; }
at() { awk -F'\t' -v t="$2" -v c="$3" '/^# /{ for (i=1;i<=NF;i++) { h=$i; sub(/^# /,"",h); sub(/\[.*/,"",h); if (h==c) k=i }; next } /^#/{next} ($1-t)^2 < 1e-12 { print $k }' "$1"; }
fesgen -G normal > n.tsv || die "fesgen -G normal"
[ "$(grep -vc '^#' n.tsv)" -eq 1235 ] || die "want 1235 rows (1.234 s at 1 ms)"; pass "one cycle of 1.234 s (MSK_GAIT_CYCLE, gaitfit's too): 1235 rows"
[ "$(awk -F'\t' '/^# /{print NF; exit}' n.tsv)" -eq 89 ] || die "88 muscles"; pass "all 88 muscles"
fesgen -G normal -d 0.01234 > n2.tsv || die "fesgen -G normal -d 0.01234"
[ "$(grep -vc '^#' n2.tsv)" -eq 101 ] || die "want 101 rows"; pass "-d 0.01234: 101 rows, one per % of the cycle"
near "$(at n2.tsv 0.617 soleus_r.excitation)" "$(tv 50 soleus_r.excitation)" 1e-9 "soleus_r at 50 % of the cycle = table"
near "$(at n2.tsv 0.1234 tibant_l.excitation)" "$(tv 10 tibant_l.excitation)" 1e-9 "tibant_l at 10 % = table"
# the one cycle time: fesgen's default is gaitfit -F's (the fitted table ends at it)
fesgen -h | grep -q 'cycle time, s \[1.234\]' || die "fesgen -h does not show the 1.234 s cycle"; pass "fesgen -h: cycle time [1.234]"
# two cycles of 1 s, selected muscles only
fesgen -G normal -n 2 -Y 1 -d 0.005 -M soleus,vaslat_l > c.tsv || die "-n 2"
[ "$(grep -vc '^#' c.tsv)" -eq 401 ] || die "rows"; [ "$(awk -F'\t' '/^# /{print NF; exit}' c.tsv)" -eq 3 ] || die "cols"
pass "-n 2 -C 1 -M soleus,vaslat_l: 401 rows, 2 muscles"
near "$(at c.tsv 1.5 soleus_r.excitation)" "$(tv 50 soleus_r.excitation)" 1e-9 "second cycle repeats the first"
a=$(tv 42 vaslat_l.excitation); b=$(tv 43 vaslat_l.excitation)
near "$(at c.tsv 0.425 vaslat_l.excitation)" "$(awk -v a=$a -v b=$b 'BEGIN{printf "%.12f", (a+b)/2}')" 1e-9 "linear between table points (42.5 %)"
# pathological: scale, delay, widening
fesgen -G normal -Y 1 -d 0.01 -M soleus -A soleus=0.5 -T 10 > p.tsv || die "-A -T"
near "$(at p.tsv 0.6 soleus_r.excitation)" "$(awk -v v=$(tv 50 soleus_r.excitation) 'BEGIN{printf "%.12f", v/2}')" 1e-9 "-A 0.5 -T 10: at 60 % half the value of 50 %"
fesgen -G normal -Y 1 -d 0.01 -M soleus -W 10 > w.tsv || die "-W"
want=$(awk -F'\t' -v c=soleus_r.excitation '/^# /{ for (i=1;i<=NF;i++) { h=$i; sub(/^# /,"",h); sub(/\[.*/,"",h); if (h==c) k=i }; next } /^#/{next} $1>=60 && $1<=70 { if ($k > m) m = $k } END { printf "%.12f", m }' "$tab")
near "$(at w.tsv 0.7 soleus_r.excitation)" "$want" 1e-9 "-W 10: at 70 % the maximum of 60..70 %"
awk -F'\t' '/^#/{next} { for (i = 2; i <= NF; i++) if ($i < 0 || $i > 1) exit 1 }' n.tsv || die "value out of [0,1]"; pass "all values in [0, 1]"
exit 0
