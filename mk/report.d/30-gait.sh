#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# 30-gait.sh -- report step: the gait fit (paper section III, Table 10, Figs
# 18-20).  Normal gait: the shipped full fit share/data/fit_normal_excitation.tsv
# (made by `gaitfit -F -f normal`, 800 simulations; provenance in its '##'
# lines) is re-simulated, not refitted.  Pathological (PwMS) gait: a reduced
# fit run here (-n 500 simulations, about 15 s), against share/data/gait_ms.tsv.
# Text to stdout; tables, angles, excitations and plots in report/gait/.
# Needs MSK_BIN, MSK_SHAREDIR; gnuplot optional.
set -eu
B=${MSK_BIN:?}
S=${MSK_SHAREDIR:?}
O=report/gait
mkdir -p "$O"
echo "== gait fit: Table 10, Figs 18-20 (pelvis fixed, right leg): $O/ =="
"$B/gaitfit" -F -T normal -i "$S/data/fit_normal_excitation.tsv" -n 0 -o "$O/fit_normal_excitation.tsv" \
	-Q "$O/fit_normal_angles.tsv" > "$O/table10_normal.tsv"
ms_rc=0
"$B/gaitfit" -F -T ms -n 500 -o "$O/fit_ms_excitation.tsv" -Q "$O/fit_ms_angles.tsv" > "$O/table10_ms.tsv" 2> "$O/fit_ms.log" || ms_rc=$?
[ "$ms_rc" -le 1 ] || { cat "$O/fit_ms.log" >&2; exit 1; }
echo
echo "Table 10: RMSE [deg] and NMSE [%] of the fitted simulation against the reference"
echo "  (normal: shipped full fit, re-simulated; PwMS: reduced fit, 500 simulations$( [ "$ms_rc" -eq 0 ] || echo ', NOT converged'))"
echo "  (the paper does not define its NMSE; the energy-normalised one matches its numbers: gaitfit(1))"
printf '  %-9s %-6s %10s %10s %12s %12s %12s\n' movement case "paper" "msk" "paper NMSE" "msk energy" "msk var"
for c in normal ms; do
	awk -F'\t' -v c=$c 'function f(v, w, p) { return (v ~ /^[-+]?(nan|NaN)$/) ? sprintf("%" w "s", "NaN") : sprintf("%" w "." p "f", v) }
		!/^#/ { printf "  %-9s %-6s %s %s %s %s %s\n", $1, c, f($3, 10, 3), f($4, 10, 3), f($5, 12, 4), f($7, 12, 4), f($6, 12, 4) }' "$O/table10_$c.tsv"
done
echo "  (PwMS ankle: the paper's RMSE is missing from its text: NaN)"
# ---- plots ----
if ! command -v gnuplot > /dev/null 2>&1; then echo "  (gnuplot not found: no plots)"; exit 0; fi
col() { awk -F'\t' -v n="$2" '/^##/ { next } /^#/ { sub(/^# ?/, ""); for (i = 1; i <= NF; i++) { h = $i; sub(/\[.*$/, "", h); if (h == n) c = i }; next } c { print $c }' "$1"; }
dat() {  # case -> cycle, then per joint: mean lo hi fit abserr
	r=$S/data/gait_$1.tsv; a=$O/fit_$1_angles.tsv
	col "$r" cycle > "$O/.c"
	set --
	for j in hip_flexion_r knee_angle_r ankle_angle_r; do
		col "$r" $j > "$O/.m$j"; col "$r" $j.sd > "$O/.s$j"; col "$a" $j > "$O/.f$j"
		paste "$O/.m$j" "$O/.s$j" "$O/.f$j" | awk -F'\t' -v OFS='\t' '{ e = $3 - $1; if (e < 0) e = -e; print $1, $1 - $2, $1 + $2, $3, e }' > "$O/.j$j"
	done
	{ printf '# cycle[%%]'; for j in hip knee ankle; do printf '\t%s.mean[deg]\t%s.lo[deg]\t%s.hi[deg]\t%s.fit[deg]\t%s.abserr[deg]' $j $j $j $j $j; done; echo
	  paste "$O/.c" "$O/.jhip_flexion_r" "$O/.jknee_angle_r" "$O/.jankle_angle_r"; }
	rm -f "$O"/.c "$O"/.m* "$O"/.s* "$O"/.f* "$O"/.j*
}
dat normal > "$O/fig18_20_normal.tsv"
dat ms > "$O/fig19_20_ms.tsv"
for fmt in png svg; do
	gnuplot -e "data='$O/fig18_20_normal.tsv'; ttl='Figs 18, 20: normal gait (gait_normal.tsv, band = SD of its 2 cycles), msk fitted simulation (shipped fit), absolute error'; out='$O/fig18_20_normal.$fmt'; fmt='$fmt'" mk/plots/gait.gp
	gnuplot -e "data='$O/fig19_20_ms.tsv'; ttl='Figs 19, 20: PwMS gait (gait_ms.tsv, constructed: share/data/README), msk fitted simulation (500 simulations), absolute error'; out='$O/fig19_20_ms.$fmt'; fmt='$fmt'" mk/plots/gait.gp
done
echo "  plots: $O/fig18_20_normal.png|svg, $O/fig19_20_ms.png|svg"
