# SPDX-License-Identifier: BSD-2-Clause
# Pulse trains: the paper's Fig 15 default, agonist/antagonist delay, ramps, and a
# streamed run checked row by row against the train formula computed here in awk.
. "$TESTDIR/../lib.sh"
# fesgen -g hip-flexion: 88 muscles, 1 s at 1 ms, hip flexors at 1 for t < 1 s (half of 2 s)
fesgen -g hip-flexion > f15.tsv || die "fesgen -g hip-flexion failed"
[ "$(grep -vc '^#' f15.tsv)" -eq 1001 ] || die "want 1001 rows"; pass "Fig 15 default: 1001 rows (0..1 s, 1 ms)"
ncol=$(awk -F'\t' '/^# /{print NF; exit}' f15.tsv)
[ "$ncol" -eq 89 ] || die "want time + 88 columns, got $ncol"; pass "time + 88 excitation columns"
grep -q 'patlig' f15.tsv && die "placeholder patlig in the output"; pass "no placeholder columns"
for mu in addbrev_r addlong_r glmed1_r iliacus_r pect_r psoas_r recfem_r sart_r tfl_r; do
	s=$(col f15.tsv "$mu.excitation" | awk 'NR<=1000{s+=$1} NR==1001{last=$1} END{print s, last}')
	[ "$s" = "1000 0" ] || die "$mu: sum of the first 1000 rows and last row = $s, want '1000 0'"
done
pass "the 9 hip flexors (Table 7) are 1 on [0, 1) s and 0 at 1 s"
for mu in bflh_r glmax1_r soleus_r iliacus_l; do
	s=$(col f15.tsv "$mu.excitation" | awk '{s+=$1} END{print s}')
	[ "$s" = "0" ] || die "$mu should be 0, sum $s"
done
pass "other muscles (and the left leg) at 0"
# agonist / antagonist: period 1 s, antagonist delayed by half a period, and by 0.2 s
fesgen -g hip-flexion -a hip-extension -P 1 -t 2 -d 0.05 -S > aa.tsv || die "trains -a failed"
at() { awk -F'\t' -v t="$2" -v c="$3" '/^#/{ if ($0 ~ /^# /) { for (i=1;i<=NF;i++) { h=$i; sub(/^# /,"",h); sub(/\[.*/,"",h); if (h==c) k=i } } next } ($1-t)^2 < 1e-12 { print $k }' "$1"; }
[ "$(at aa.tsv 0.25 psoas_r.excitation) $(at aa.tsv 0.25 glmax1_r.excitation)" = "1 0" ] || die "t=0.25"
[ "$(at aa.tsv 0.75 psoas_r.excitation) $(at aa.tsv 0.75 glmax1_r.excitation)" = "0 1" ] || die "t=0.75"
[ "$(at aa.tsv 1.25 psoas_r.excitation) $(at aa.tsv 1.5 glmax1_r.excitation)" = "1 1" ] || die "second period"
pass "-D default 0.5: antagonist on while the agonist is off"
fesgen -g hip-flexion -a hip-extension -P 1 -t 1 -d 0.05 -S -D 0.2s > ab.tsv || die "-D 0.2s failed"
v=$(for t in 0.15 0.2 0.65 0.7; do at ab.tsv $t bflh_r.excitation; done | tr '\n' ' ')
[ "$v" = "0 1 1 0 " ] || die "-D 0.2s: bflh_r at 0.15 0.2 0.65 0.7 = $v"; pass "-D 0.2s: antagonist on [0.2, 0.7) s"
# ramps: soleus, period 1, duty 0.6, amplitude 0.8, rise 0.1, fall 0.2
fesgen -M soleus -P 1 -w 0.6 -A 0.8 -E 0.1:0.2 -t 1 -d 0.05 -S > r.tsv || die "ramps failed"
near "$(at r.tsv 0.05 soleus_r.excitation)" 0.4 1e-12 "rise half way: 0.4"
near "$(at r.tsv 0.3 soleus_r.excitation)" 0.8 1e-12 "plateau: 0.8"
near "$(at r.tsv 0.5 soleus_r.excitation)" 0.4 1e-12 "fall half way: 0.4"
near "$(at r.tsv 0.6 soleus_r.excitation)" 0 1e-12 "off at 0.6 s"
# streamed run checked row by row: every row's time and value against the formula
fesgen -M tibant -a soleus -P 0.3 -w 0.4 -A 0.7 -E 0.02:0.03 -D 0.1s -t 1.5 -d 0.001 -S -u > s.tsv || die "stream failed"
awk -F'\t' '
	function tr(t, d,   P, W, tau) { P = 0.3; W = 0.12; if (t < d - 1e-12) return 0
		tau = (t - d) - P * int((t - d) / P + 1e-9); if (tau < 1e-9) tau = 0
		if (tau >= W - 1e-9) return 0; if (tau < 0.02) return 0.7 * tau / 0.02
		if (tau > W - 0.03) return 0.7 * (W - tau) / 0.03; return 0.7 }
	/^#/ { next }
	{ n++; t = (n - 1) * 0.001; if (($1 - t)^2 > 1e-20) { print "row " n ": time " $1; bad++ }
	  e1 = tr(t, 0); e2 = tr(t, 0.1)
	  if (($2 - e2)^2 > 1e-18 || ($3 - e1)^2 > 1e-18) { print "row " n " t=" t ": " $2 " " $3 " want " e2 " " e1; bad++ } }
	END { if (n != 1501) { print "rows " n; bad++ }; exit bad > 0 }' s.tsv || die "row-by-row check"
grep '^# ' s.tsv | grep -q '^# time\[s\]	soleus_r.excitation\[-\]	tibant_r.excitation\[-\]$' || die "header: $(head -2 s.tsv)"
pass "1501 streamed rows match the train formula row by row"
# streaming: a long run cut by head returns at once
start=$(date +%s)
timeout 20 fesgen -g hip-flexion -t 100000 -u | head -5 > h.txt
[ "$(wc -l < h.txt)" -eq 5 ] || die "head got $(wc -l < h.txt) lines"
[ $(( $(date +%s) - start )) -lt 10 ] || die "not streamed"; pass "rows stream (head -5 of a 1e8-row run returns)"
# stimulation: 100 mA x 300 us = 30 uC saturates recruitment; value = s*Af(30;8.5) + (1-s)*Af(30;17), s = slow_frac
fesgen -M soleus -i 100 -S -t 0.1 -d 0.1 > st.tsv || die "stimulation failed"
s=$(awk -F'\t' '/^# /{ for (i=1;i<=NF;i++) { h=$i; sub(/^# /,"",h); sub(/\[.*/,"",h); if (h=="slow_frac") k=i }; next } /^#/{next} $1=="soleus_r" && k { print $k }' "$MSK_SHAREDIR/models/default/fibres.tsv")
[ -n "$s" ] || s=0.5    # model default until muscles.tsv has the column
want=$(awk -v s=$s 'BEGIN { a = 1 - exp(-((30/8.5)/1.176)^2.1); b = 1 - exp(-((30/17)/1.176)^2.1); printf "%.12f", s*a + (1-s)*b }')
near "$(at st.tsv 0 soleus_r.excitation)" "$want" 2e-5 "-i 100 mA x 300 us (saturating), 30 Hz: s Af(30; 8.5) + (1-s) Af(30; 17), s = $s"
exit 0
