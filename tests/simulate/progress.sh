# SPDX-License-Identifier: BSD-2-Clause
# Long runs show progress with an estimate of the time left on stderr when it
# is a terminal (a pseudo-terminal from script(1) here); -q silences it; not
# a terminal (a pipe, a file): nothing, so logs and pipelines stay clean.
. "$TESTDIR/../lib.sh"
command -v script > /dev/null || skip "no script(1) for a pseudo-terminal"
fesgen -g hip-flexion -t 3 > in.tsv
script -qec "$MSK_BIN/simulate -t 3 in.tsv > out.tsv" /dev/null < /dev/null | tr '\r' '\n' | grep . > prog.txt || die "simulate under a terminal: $(cat prog.txt)"
tail -1 prog.txt | grep -q '^simulate: 3 of 3 s (100 %), [0-9.]* s *$' || die "final line: $(tail -1 prog.txt)"
pass "a terminal: the final progress line (3 of 3 s, 100 %)"
n=$(grep -c 'about [0-9.]* s left' prog.txt)
if [ "$n" -ge 1 ]; then
	# each estimate: elapsed * (1 - f) / f for the fraction f it shows
	# ("simulate: D of 3 s (P %), E s, about L s left"; E and L printed to 0.1 s)
	awk '/about/ { f = $2 / 3; e = $(NF - 5) + 0; l = $(NF - 2) + 0; w = e * (1 - f) / f; d = l - w; if (d < 0) d = -d
		 if (!(f > 0) || d > 0.05 * (1 - f) / f + 0.06) bad = 1; k++ } END { exit bad || !k }' prog.txt ||
		die "estimates: $(cat prog.txt)"
	pass "$n intermediate lines; each estimate = elapsed (1 - f) / f"
else
	echo "# the run took under 0.5 s: no intermediate line to check"
fi
grep -v '^## ' out.tsv | head -1 | grep -q '^# time' || die "stdout carries the table only"
script -qec "$MSK_BIN/simulate -q -t 3 in.tsv > out2.tsv" /dev/null < /dev/null > q.txt
[ ! -s q.txt ] || die "-q: $(cat q.txt)"
pass "-q: no progress"
simulate -t 3 in.tsv > out3.tsv 2> e.txt
[ ! -s e.txt ] || die "stderr not a terminal: $(cat e.txt)"
pass "stderr not a terminal: no progress"
