#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# bench_gaitfit.sh -- the default gait fit (`gaitfit -F -f normal`: static
# optimisation first guess, GN_DIRECT_L then LN_BOBYQA, 800 simulations of one
# 1.234 s cycle) on one core: RMSE of hip, knee and ankle flexion against the
# shipped normal reference, wall time, machine load; and in the same run the
# baseline of the start alone (-n 0: static optimisation and one simulation),
# so the fit's cost is also a ratio that the machine's load does not move.
# Targets: RMSE <= 2 deg at each joint (the paper, Table 10: 2.22, 2.79,
# 0.96 deg) in under 30 s.  Needs MSK_BIN and MSK_SHAREDIR (make bench sets them).
B=${MSK_BIN:?}
tmp=$(mktemp -d "${TMPDIR:-/tmp}/bench_gaitfit.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT INT TERM
one=; command -v taskset > /dev/null 2>&1 && one="taskset -c 0"
load0=$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null)
t0=$(date +%s%N)
$one "$B/gaitfit" -F -f normal -o "$tmp/exc.tsv" > "$tmp/rep.tsv" 2> "$tmp/err.txt"
rc=$?
t1=$(date +%s%N)
load1=$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null)
ms=$(( (t1 - t0) / 1000000 ))
[ -s "$tmp/rep.tsv" ] || { echo "bench_gaitfit: gaitfit failed: $(cat "$tmp/err.txt")" >&2; exit 1; }
t2=$(date +%s%N)
$one "$B/gaitfit" -F -f normal -n 0 -q -o "$tmp/exc0.tsv" > /dev/null 2>> "$tmp/err.txt" ||
	{ echo "bench_gaitfit: gaitfit -n 0 failed: $(cat "$tmp/err.txt")" >&2; exit 1; }
t3=$(date +%s%N)
ms0=$(( (t3 - t2) / 1000000 ))
r() { awk -F'\t' -v j="$1" '$1 == j { printf "%.3f", $2 }' "$tmp/rep.tsv"; }
h=$(r hip_flexion_r); k=$(r knee_angle_r); a=$(r ankle_angle_r)
sims=$(sed -n 's/.*; \([0-9]*\) simulations,.*/\1/p' "$tmp/exc.tsv")
verdict=$(awk -v h="$h" -v k="$k" -v a="$a" -v ms="$ms" 'BEGIN {
	v = (h <= 2 && k <= 2 && a <= 2) ? "RMSE ok" : "RMSE ABOVE TARGET"
	v = v ", " (ms < 30000 ? "time ok" : "SLOW"); print v }')
printf 'gaitfit -F -f normal: rmse hip %s, knee %s, ankle %s deg (paper 2.22, 2.79, 0.96; target <= 2); %s simulations, %.1f s wall (target < 30 s)%s: %s; exit %d; load %s -> %s (cores %s)\n' \
	"$h" "$k" "$a" "$sims" "$(echo "$ms" | awk '{ print $1 / 1000 }')" "${one:+, one core}" "$verdict" "$rc" "$load0" "$load1" "$(nproc)"
printf 'gaitfit -F -n 0 (the start alone: static optimisation, one simulation) %.2f s in the same run: the fit is %s x its start\n' \
	"$(echo "$ms0" | awk '{ print $1 / 1000 }')" "$(awk -v a="$ms" -v b="$ms0" 'BEGIN { printf "%.1f", (b > 0 ? a / b : 0) }')"

# The whole-cycle walking fit beside it (`gaitfit -W`: both legs, free pelvis,
# foot contact; subject01 walk1 from ../shared; skipped without it): wall and
# CPU time (target one cycle <= 60 s on one core), the worst joint RMSE,
# ground reactions, residuals and reserves against the bounds of issue 10.
O=$(cd "$(dirname "$0")/../.." 2>/dev/null && pwd)/shared/reference/opensim
if [ -f "$O/subject01_walk1_ik.mot" ]; then
	load0=$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null)
	t0=$(date +%s%N)
	$one "$B/gaitfit" -W -q -f "$O/subject01_walk1_ik.mot" -X knee_angle_r,knee_angle_l \
		-y "$O/gait2392_pipeline/subject01_walk1_grf.xml" -o "$tmp/wexc.tsv" > "$tmp/wrep.tsv" 2> "$tmp/werr.txt"
	rc=$?
	t1=$(date +%s%N)
	load1=$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null)
	w() { awk -F'\t' -v j="$1" '$1 == j { print $2 }' "$tmp/wrep.tsv"; }
	worst=$(awk -F'\t' '$1 ~ /^rmse\./ && $3 == "deg" && $2 > m { m = $2; n = $1 } END { printf "%s %.3g", n, m }' "$tmp/wrep.tsv")
	printf 'gaitfit -W (whole cycle, subject01 walk1): %.1f s wall, %s s of the fit; worst angle RMSE %s deg; GRF RMSE vertical %s, fore-aft %s %%BW; residual force RMS %s N, moment RMS %s N*m; peak reserve %s %% of the net moment; exit %d; load %s -> %s\n' \
		"$(echo $(( (t1 - t0) / 1000000 )) | awk '{ print $1 / 1000 }')" "$(w seconds)" "$worst" "$(w grf_rmse.vertical)" "$(w grf_rmse.fore_aft)" \
		"$(w residual_force.rms)" "$(w residual_moment.rms)" "$(w reserve.peak_ratio)" "$rc" "$load0" "$load1"
else
	echo "gaitfit -W: skipped (no ../shared/reference/opensim)"
fi
