# SPDX-License-Identifier: BSD-2-Clause
# Seams between the tools (issue 12): simulate -f with its defaults, -h and
# the man page agreeing with the step the tool uses; gaitfit -F's excitation
# table reproducing the fitted motion in simulate by itself (its msk-state
# line); the provenance line of every tool's table.
. "$TESTDIR/../lib.sh"
M=$TESTDIR/../../man
# 1. fesgen | simulate -f with every default
fesgen -g hip-flexion | simulate -f -s time,hip_flexion_r > f.tsv 2> err.txt || die "fesgen | simulate -f: $(cat err.txt)"
pass "fesgen -g hip-flexion | simulate -f exits 0"
set -- $(sed -n 's/^## simulate -m default -k \([0-9.e-]*\) -d \([0-9.e-]*\) -f:.*/\1 \2/p' f.tsv)
[ $# -eq 2 ] || die "no effective-options line in f.tsv"
k=$1; d=$2
awk -v k="$k" -v d="$d" 'BEGIN { r = d / k; exit !(r >= 1 && (r - int(r + 0.5))^2 < 1e-12 && d >= 0.01 && d - k < 0.01) }' ||
	die "-d $d is not the multiple of the step $k nearest 0.01 s rounding up"
pass "default -d $d: the multiple of the fast step $k nearest 0.01 s"
near "$(col f.tsv time | sed -n 2p)" "$d" 1e-12 "second row at t = -d"
simulate -h | grep -q -- "-k STEP .*with -f $k\]" || die "simulate -h: fast step is not $k: $(simulate -h | grep -- '-k STEP')"
pass "simulate -h gives the fast step simulate uses ($k)"
tr '\n' ' ' < "$M/simulate.1" | grep -q "with \.B \\\\-f $k\]" || die "man page: fast step not $k"
pass "simulate(1) gives the same fast step"
simulate -h | grep -q "with -f $d s" || die "simulate -h: default -d with -f is not $d"
pass "simulate -h gives the default -d with -f ($d)"
simulate -d 0.01 -f < /dev/null 2> err.txt; [ $? -eq 2 ] && grep -q 'not a multiple of the step' err.txt || die "-d 0.01 -f must still be refused"
pass "an explicit -d that is not a multiple is still a usage error"

# 2. gaitfit -F table -> simulate: the fitted motion (reduced fit: 6 simulations)
gaitfit -F -f normal -n 6 -G 3 -A 90 -o fit.tsv -Q ang.tsv > rep.tsv 2> err.txt || die "gaitfit -F: $(cat err.txt)"
grep -q '^## msk-state: -k 0.002 -d 0.002 -p ' fit.tsv || die "no msk-state line in fit.tsv"
pass "the fit's table carries its state (## msk-state:)"
simulate fit.tsv > sim.tsv 2> err.txt || die "simulate fit.tsv: $(cat err.txt)"
pass "simulate fit.tsv runs with no other option"
# the fit samples its simulation at the frames t = 1.234 f/100 by linear
# interpolation between steps: the same on simulate's rows, every frame
for j in hip_flexion_r knee_angle_r ankle_angle_r; do
	col sim.tsv time > t.txt; col sim.tsv $j > q.txt; col ang.tsv $j > a.txt
	e=$(paste t.txt q.txt > tq.txt; awk 'FNR == NR { n++; t[n] = $1; q[n] = $2; next }
		{ tf = 1.234 * (FNR - 1) / 100; while (k < n - 1 && t[k + 2] <= tf + 1e-12) k++
		  w = (tf - t[k + 1]) / (t[k + 2] - t[k + 1]); v = q[k + 1] + w * (q[k + 2] - q[k + 1]) - $1
		  if (v < 0) v = -v; if (v > m) m = v; f++ }
		END { if (f != 101) print "frames", f; else printf "%.3g\n", m }' tq.txt a.txt)
	near "$e" 0 0.01 "$j: simulate fit.tsv = the fitted motion at all 101 frames (max |diff| deg)"
done
# report mode agrees: RMSE of simulate's run against the fit's own angles
gaitfit -f ang.tsv -e 0,1.234 sim.tsv > r2.tsv || die "gaitfit -f ang.tsv"
for j in hip_flexion_r knee_angle_r ankle_angle_r; do
	near "$(awk -F'\t' -v j=$j '$1 == j { print $5 }' r2.tsv)" 0 0.01 "$j: peak error of simulate's run vs the fit (gaitfit report, deg)"
done
# before the state line this run was far off: without it (defaults) it is
grep -v '^## msk-state:' fit.tsv > nostate.tsv
simulate -d 0.002 nostate.tsv > ns.tsv || die "simulate nostate.tsv"
gaitfit -f ang.tsv -e 0,1.234 ns.tsv > r3.tsv || die "gaitfit -f ang.tsv ns.tsv"
awk -F'\t' '$1 == "knee_angle_r" { exit !($2 > 1) }' r3.tsv || die "without the state line the run should differ (knee RMSE $(awk -F'\t' '$1 == "knee_angle_r" { print $2 }' r3.tsv))"
pass "without the state line the run is another motion (the test can fail)"
# options on the command line win over the table's
simulate -p hip_flexion_r=10 -k 0.001 -s time,hip_flexion_r fit.tsv > o.tsv || die "simulate -p -k fit.tsv"
near "$(col o.tsv hip_flexion_r | head -1)" 10 1e-9 "-p on the command line wins over the table's"
near "$(col o.tsv time | sed -n 2p)" 0.002 1e-12 "-k 0.001 on the command line with the table's -d 0.002"
# a damaged state line: the file named, exit 1
sed 's/^## msk-state: -k 0.002/## msk-state: -k 0.5/' fit.tsv > bad1.tsv
expect_fail 1 "bad1.tsv: '## msk-state:' line: -k: step must be in (0, 0.1\] s, found '0.5'" simulate bad1.tsv
sed 's/^## msk-state: -k/## msk-state: -q 1 -k/' fit.tsv > bad2.tsv
expect_fail 1 "bad2.tsv: '## msk-state:' line: expected -k STEP.*found '-q'" simulate bad2.tsv
sed 's/^## msk-state: -k 0.002 -d 0.002 -p hip_flexion_r=/## msk-state: -k 0.002 -d 0.002 -p hip_flexxion_r=/' fit.tsv > bad3.tsv
expect_fail 1 "unknown coordinate 'hip_flexxion_r'" simulate bad3.tsv
sed 's/^## msk-state: -k 0.002 -d 0.002/## msk-state: -k 0.002 -d 0.003/' fit.tsv > bad4.tsv
expect_fail 1 "-d 0.003 is not a multiple of the step 0.002" simulate bad4.tsv

# 3. provenance: every table starts with the command that made it
[ "$(head -1 fit.tsv)" = "## gaitfit -F -f normal -n 6 -G 3 -A 90 -o fit.tsv -Q ang.tsv  # msk $(gaitfit -V | awk '{ print $3 }')" ] ||
	die "fit.tsv first line: $(head -1 fit.tsv)"
pass "gaitfit -F table: first line is the command"
for f in ang.tsv rep.tsv; do
	head -1 $f | grep -q '^## gaitfit -F -f normal -n 6 -G 3 -A 90 -o fit.tsv -Q ang.tsv  # msk ' || die "$f first line: $(head -1 $f)"
done
pass "gaitfit's angles and report start with the command"
head -1 sim.tsv | grep -q '^## simulate fit.tsv  # msk ' || die "sim.tsv: $(head -1 sim.tsv)"
fesgen -g hip-flexion -t 0.1 -o 'my exc.tsv' && head -1 'my exc.tsv' | grep -q "^## fesgen -g hip-flexion -t 0.1 -o 'my exc.tsv'  # msk " ||
	die "fesgen: quoted operand: $(head -1 'my exc.tsv')"
pass "simulate and fesgen: the command, shell-quoted"
momentarm -j knee_angle_r -r 0:10:5 -M bflh_r | head -1 | grep -q '^## momentarm -j knee_angle_r -r 0:10:5 -M bflh_r  # msk ' || die "momentarm"
isometric -j knee_angle_r -r 0:10:5 | head -1 | grep -q '^## isometric -j knee_angle_r -r 0:10:5  # msk ' || die "isometric"
mkmodel -s -n default | head -1 | grep -q '^## mkmodel -s -n default  # msk ' || die "mkmodel -s"
pass "momentarm, isometric, mkmodel -s: the command first"
# the command replays: run the first line of a table as a command, same table
cmd=$(head -1 sim.tsv | sed 's/^## //; s/  # msk .*//')
sh -c "$cmd" > sim2.tsv && cmp -s sim.tsv sim2.tsv || die "replaying '$cmd' gives another table"
pass "the provenance line replays to the same table"

# 4. from a source tree the tools find share/ without MSK_SHAREDIR
case "$MSK_BIN" in
*/build*/bin)
	env -u MSK_SHAREDIR "$MSK_BIN/mkmodel" -s -n default > s.tsv 2> err.txt || die "no MSK_SHAREDIR: $(cat err.txt)"
	grep -q "^## source	$(cd "$MSK_BIN/../.." && pwd)/share/models/default" s.tsv || die "source: $(grep '## source' s.tsv)"
	pass "mkmodel -n default without MSK_SHAREDIR finds the tree's share/"
	env -u MSK_SHAREDIR "$MSK_BIN/gaitfit" -f normal ang.tsv > /dev/null || die "gaitfit -f normal without MSK_SHAREDIR"
	pass "gaitfit -f normal without MSK_SHAREDIR" ;;
*) echo "# MSK_BIN is not a source tree's build/bin: share lookup checked by tests/install" ;;
esac
