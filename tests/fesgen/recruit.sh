# SPDX-License-Identifier: BSD-2-Clause
# Recruitment curves (-K) and -k on a train; default model: slow_frac and u_rec of the model tables.
. "$TESTDIR/../lib.sh"
at() { awk -F'\t' -v t="$2" -v c="$3" '/^# /{ for (i=1;i<=NF;i++) { h=$i; sub(/^# /,"",h); sub(/\[.*/,"",h); if (h==c) k=i }; next } /^#/{next} ($1-t)^2 < 1e-12 { print $k }' "$1"; }
mu=vaslat_r
s=$(awk -F'\t' -v m=$mu '/^# /{ for (i=1;i<=NF;i++) { h=$i; sub(/^# /,"",h); sub(/\[.*/,"",h); if (h=="slow_frac") k=i }; next } /^#/{next} $1==m && k { print $k }' "$MSK_SHAREDIR/models/default/fibres.tsv")
[ -n "$s" ] || s=0.5    # model default until the table has the column
ur=$(awk -F'\t' -v m=$mu '/^# /{ for (i=1;i<=NF;i++) { h=$i; sub(/^# /,"",h); sub(/\[.*/,"",h); if (h=="u_rec") k=i }; next } /^#/{next} $1==m && k { print $k }' "$MSK_SHAREDIR/models/default/fibres.tsv")
[ -n "$ur" ] || ur=0.8
fesgen -K -M $mu -N natural > n.tsv || die "-K natural"
[ "$(grep -vc '^#' n.tsv)" -eq 101 ] || die "101 rows"; pass "-K: 101 rows u = 0..1"
u=$(awk -v s=$s -v r=$ur 'BEGIN { printf "%.2f", s * r / 2 }')
near "$(at n.tsv $u $mu.slow)" "$(awk -v u=$u -v r=$ur 'BEGIN{printf "%.12f", u/r}')" 1e-9 "natural: slow part = u / u_rec (u_rec $ur) below slow_frac"
near "$(at n.tsv $u $mu.fast)" 0 0 "natural: no fast units at u = $u"
near "$(at n.tsv 1 $mu.recruited)" 1 1e-12 "natural: all recruited at u = 1"
awk -F'\t' '/^#/{next} { if ($2 < p - 1e-15) exit 1; p = $2 }' n.tsv || die "not monotone"; pass "monotone"
fesgen -K -M $mu -N fes > f.tsv || die "-K fes"
h=$(awk -v r=$ur 'BEGIN { printf "%.2f", r / 2 }')
near "$(at f.tsv $h $mu.recruited)" 0.5 1e-9 "fes: half recruited at u_rec/2"
near "$(at f.tsv $h $mu.slow)" "$(awk -v s=$s 'BEGIN{printf "%.12f", s/2}')" 1e-9 "fes: slow_frac/2 slow at u_rec/2 (non-selective)"
fesgen -K -M $mu -N natural -e equal > e.tsv || die "-K equal"
q=$(awk -v r=$ur 'BEGIN { printf "%.2f", r / 4 }')
near "$(at e.tsv $q $mu.slow)" "$(awk -v s=$s 'BEGIN{printf "%.12f", s/2}')" 1e-9 "equal apportion: half the slow pool at u_rec/4"
# -k on a train: amplitude 0.4 through natural recruitment
fesgen -M $mu -A 0.4 -N natural -S -t 0.01 -d 0.01 > k.tsv || die "-k natural on a train"
near "$(at k.tsv 0 $mu.excitation)" "$(awk -v r=$ur 'BEGIN{v = 0.4 / r; if (v > 1) v = 1; printf "%.12f", v}')" 1e-9 "-k natural: train 0.4 -> recruited 0.4/u_rec"
# stimulation curve: zero below the 3 uC threshold (10 mA at 300 us)
fesgen -K -M $mu -i 100 > i.tsv || die "-K -i"
near "$(at i.tsv 9 $mu.recruited)" 0 0 "9 mA x 300 us = 2.7 uC: below threshold"
near "$(at i.tsv 55 $mu.recruited)" "$(awk -v s=$s 'BEGIN { a = 1 - exp(-((30/8.5)/1.176)^2.1); b = 1 - exp(-((30/17)/1.176)^2.1); printf "%.12f", 0.5*(s*a + (1-s)*b) }')" 2e-5 "55 mA: half recruited, times Af(30 Hz)"
exit 0
