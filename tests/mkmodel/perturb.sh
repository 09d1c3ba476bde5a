# mkmodel -P/-R: seeded perturbation of F0, lopt, lts (Monte Carlo): the same
# seed gives the same model file byte for byte, another seed another; the
# factors against the unperturbed summary stay within 1 -+ 3 SD and both legs
# agree; -P 0 is the unperturbed model; bad -P/-R are usage errors.
. "$TESTDIR/../lib.sh"
mkmodel -q -P 0.1 -R 7 -o a.msk default || die "mkmodel -P -R 7"
mkmodel -q -P 0.1:0.1:0.1 -R 7 -o b.msk default || die "mkmodel -P -R 7 (b)"
mkmodel -q -P 0.1 -R 8 -o c.msk default || die "mkmodel -P -R 8"
cmp -s a.msk b.msk || die "seed 7 twice: the model files differ"; pass "seed 7 twice: byte-identical model files"
cmp -s a.msk c.msk && die "seeds 7 and 8 give the same model"; pass "seeds 7 and 8: different model files"
mkmodel -q -o d.msk default && mkmodel -q -P 0 -R 5 -o z.msk default || die "mkmodel -P 0"
mkmodel -s -c ./d.msk | grep -v '^##' > d.sum
mkmodel -s -c ./z.msk | grep -v '^##' > z.sum
cmp -s d.sum z.sum || die "-P 0: the muscles differ from the unperturbed model"; pass "-P 0: the unperturbed muscles"
mkmodel -s -c ./a.msk > a.sum
grep -q '^## source.*(perturbed: -P 0.1:0.1:0.1 -R 7)' a.sum || die "the source line does not name the perturbation"
pass "the summary's source line names -P and -R"
# per muscle and column (f0, lopt, lts): ratio within [0.7, 1.3], not all 1;
# right and left rows of a name equal
r=$(grep -v '^##' a.sum | awk -F'\t' 'NR == FNR { if (!/^#/) { f[$1] = $3; l[$1] = $4; t[$1] = $5 }; next }
	/^#/ || $10 == 1 { next }
	{ for (k = 3; k <= 5; k++) { v = (k == 3 ? f[$1] : k == 4 ? l[$1] : t[$1]) / $k
	    if (v < 0.7 || v > 1.3) bad++; if (v != 1) moved++; n++ } }
	END { printf "%d %d %d\n", n, moved, bad }' - d.sum)
set -- $r
[ "$1" -eq 264 ] && [ "$2" -eq 264 ] && [ "$3" -eq 0 ] || die "factors: $r (want 264 moved, none beyond 3 SD)"
pass "264 parameters moved, all within 1 -+ 0.3"
asym=$(grep -v '^#' a.sum | awk -F'\t' '{ b = $1; sub(/_[rl]$/, "", b); v = $3 " " $4 " " $5; if (b in s && s[b] != v) n++; s[b] = v } END { print n + 0 }')
[ "$asym" -eq 0 ] || die "$asym muscles differ between the legs"; pass "both legs' muscles get the same factors"
expect_fail 2 "must each be in \[0, 0.3\]" mkmodel -c -P 0.31 default
expect_fail 2 "-P: 'x' is not SD" mkmodel -c -P x default
expect_fail 2 "-P: '0.1:0.1' is not SD" mkmodel -c -P 0.1:0.1 default
expect_fail 2 "-R: '-1' is not a seed" mkmodel -c -P 0.1 -R -1 default
expect_fail 2 "-R: '4294967296' is not a seed" mkmodel -c -P 0.1 -R 4294967296 default
expect_fail 2 "-R needs -P" mkmodel -c -R 3 default
expect_fail 2 "-P: .nan. is not SD" mkmodel -o bad.msk -P nan default
[ ! -e bad.msk ] || die "a model file written after a bad -P"; pass "no model file after a bad -P"
