# SPDX-License-Identifier: BSD-2-Clause
# gaitfit -F shows progress (simulations done of -n, the time left) on stderr
# when it is a terminal (script(1) gives a pseudo-terminal); -q silences it;
# not a terminal: nothing.
. "$TESTDIR/../lib.sh"
command -v script > /dev/null || skip "no script(1) for a pseudo-terminal"
script -qec "$MSK_BIN/gaitfit -F -f normal -n 8 -G 4 -A 90 -o f.tsv > r.tsv" /dev/null < /dev/null | tr '\r' '\n' | grep . > prog.txt
tail -1 prog.txt | grep -q '^gaitfit -F: 8 of 8 simulations (100 %), [0-9.]* s *$' || die "final line: $(tail -2 prog.txt)"
pass "a terminal: the progress line ends at 8 of 8 simulations"
[ -s f.tsv ] && grep -q '^hip_flexion_r	' r.tsv || die "the fit's outputs"
script -qec "$MSK_BIN/gaitfit -q -F -f normal -n 2 -G 1 -A 90 -o f2.tsv > /dev/null" /dev/null < /dev/null > q.txt
[ ! -s q.txt ] || die "-q: $(cat q.txt)"
pass "-q: no progress"
gaitfit -F -f normal -n 2 -G 1 -A 90 -o f3.tsv > /dev/null 2> e.txt
[ ! -s e.txt ] || die "not a terminal: $(cat e.txt)"
pass "stderr not a terminal: no progress"
