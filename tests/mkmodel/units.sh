# SPDX-License-Identifier: BSD-2-Clause
# Units in the model tables and in time columns: a unit of the kind a column
# holds is converted, a unit of another kind is refused with
# file:line:column.  Before: mass[cm], f0[kg] and lopt[ms] were accepted as
# if they were g, N and cm, and time[ms] was read as seconds by simulate.
. "$TESTDIR/../lib.sh"
src="$MSK_SHAREDIR/models/default"
fresh() { rm -rf m; cp -R "$src" m; }
# header NEW: muscles.tsv's header with one label replaced (sed expression)
hdr() { sed "1,/^# /{/^# /s/$1/}" "$src/muscles.tsv" > m/muscles.tsv; }
hl=$(grep -n '^# ' "$src/muscles.tsv" | head -1 | cut -d: -f1)
fresh; hdr 'mass\[g\]/mass[cm]'
expect_fail 1 "m/muscles.tsv:$hl:6: column 'mass\[cm\]': unit 'cm' is not a mass" mkmodel -n m
fresh; hdr 'f0\[N\]/f0[kg]'
expect_fail 1 "m/muscles.tsv:$hl:8: column 'f0\[kg\]': unit 'kg' is not a force" mkmodel -n m
fresh; hdr 'lopt\[cm\]/lopt[ms]'
expect_fail 1 "m/muscles.tsv:$hl:3: column 'lopt\[ms\]': unit 'ms' is not a length" mkmodel -n m
fresh; sed "1,/^# /{/^# /s/mass\[kg\]/mass[deg]/}" "$src/bodies.tsv" > m/bodies.tsv
expect_fail 1 "m/bodies.tsv:[0-9]*:2: column 'mass\[deg\]': unit 'deg' is not a mass" mkmodel -n m
# units of the right kind convert: lopt in mm, f0 in kN, mass in kg give
# the same model as the original cm, N and g
mkmodel -s -n "$src" > want.tsv || die "default model"
fresh
awk -F'\t' -v OFS='\t' -v CONVFMT=%.17g -v OFMT=%.17g '/^##/ { print; next }
	/^# / { sub(/lopt\[cm\]/, "lopt[mm]"); sub(/f0\[N\]/, "f0[kN]"); sub(/mass\[g\]/, "mass[kg]"); print; next }
	{ $3 = $3 * 10; $8 = $8 / 1000; $6 = $6 / 1000; print }' "$src/muscles.tsv" > m/muscles.tsv
mkmodel -q -s -n m > got.tsv 2> err.txt || die "converted units refused: $(cat err.txt)"
# the summary prints f0 and lopt with 10 digits; the awk rewrite keeps them
awk -F'\t' 'NR == FNR { if (!/^#/) w[$1] = $3 " " $4; next }
	!/^#/ { split(w[$1], a, " "); n++
		if ((a[1] - $3) ^ 2 > (1e-9 * a[1]) ^ 2 || (a[2] - $4) ^ 2 > (1e-9 * a[2]) ^ 2) { print "differs: " $0; bad = 1 } }
	END { if (!n) { print "no rows"; bad = 1 } exit bad }' want.tsv got.tsv || die "mm/kN/kg model differs"
pass "lopt[mm], f0[kN], mass[kg] give the model of lopt[cm], f0[N], mass[g]"

# time columns: the same excitations in ms and in s give the same motion
printf '# time[s]\tbflh_r.excitation\trecfem_r.excitation\n0\t0.2\t0\n0.1\t0.6\t0.3\n0.2\t0.1\t0.5\n' > s.tsv
awk -F'\t' -v OFS='\t' '/^#/ { sub(/time\[s\]/, "time[ms]"); print; next } { $1 = $1 * 1000; print }' s.tsv > ms.tsv
simulate -z -t 0.2 s.tsv > a.tsv || die "simulate time[s]"
simulate -z -t 0.2 ms.tsv > b.tsv || die "simulate time[ms]"
[ "$(grep -vc '^#' a.tsv)" -gt 10 ] || die "simulate wrote too few rows"
same_data a.tsv b.tsv || die "time[ms] and time[s] simulate differently: $(diff a.tsv b.tsv | head -4)"
pass "simulate: time[ms] = time[s] x 1000 (same motion, $(grep -vc '^#' a.tsv) rows)"
printf '# time[m]\tbflh_r.excitation\n0\t0.1\n1\t0.1\n' > m.tsv
expect_fail 1 "m.tsv:1:1: column 'time\[m\]': unit 'm' is not a time" simulate -z m.tsv
