# SPDX-License-Identifier: BSD-2-Clause
# mkmodel -P/-S: seeded perturbation of F0, lopt, lts (Monte Carlo): the same
# seed gives the same model file byte for byte, another seed another; the
# factors against the unperturbed summary stay within 1 -+ 3 SD and both legs
# agree; -P 0 is the unperturbed model; bad -P/-S are usage errors.
. "$TESTDIR/../lib.sh"
mkmodel -q -P 0.1 -S 7 -o a.msk default || die "mkmodel -P -S 7"
mkmodel -q -P 0.1:0.1:0.1 -S 7 -o b.msk default || die "mkmodel -P -S 7 (b)"
mkmodel -q -P 0.1 -S 8 -o c.msk default || die "mkmodel -P -S 8"
cmp -s a.msk b.msk || die "seed 7 twice: the model files differ"; pass "seed 7 twice: byte-identical model files"
cmp -s a.msk c.msk && die "seeds 7 and 8 give the same model"; pass "seeds 7 and 8: different model files"
mkmodel -q -o d.msk default && mkmodel -q -P 0 -S 5 -o z.msk default || die "mkmodel -P 0"
mkmodel -s -n ./d.msk | grep -v '^##' > d.sum
mkmodel -s -n ./z.msk | grep -v '^##' > z.sum
cmp -s d.sum z.sum || die "-P 0: the muscles differ from the unperturbed model"; pass "-P 0: the unperturbed muscles"
mkmodel -s -n ./a.msk > a.sum
grep -q '^## source.*(perturbed: -P 0.1:0.1:0.1 -S 7)' a.sum || die "the source line does not name the perturbation"
pass "the summary's source line names -P and -S"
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
expect_fail 2 "must each be in \[0, 0.3\]" mkmodel -n -P 0.31 default
expect_fail 2 "-P: 'x' is not SD" mkmodel -n -P x default
expect_fail 2 "-P: '0.1:0.1' is not SD" mkmodel -n -P 0.1:0.1 default
expect_fail 2 "-S: '-1' is not a seed" mkmodel -n -P 0.1 -S -1 default
expect_fail 2 "-S: '4294967296' is not a seed" mkmodel -n -P 0.1 -S 4294967296 default
expect_fail 2 "-S needs -P" mkmodel -n -S 3 default
expect_fail 2 "-P: .nan. is not SD" mkmodel -o bad.msk -P nan default
[ ! -e bad.msk ] || die "a model file written after a bad -P"; pass "no model file after a bad -P"
# F0 alone (-P 0.1:0:0): every muscle's equilibrium force scales with its F0,
# so the knee flexion moment at every angle is the sum of the unperturbed
# muscles' moments times their F0 factors (from the summaries)
mkmodel -q -P 0.1:0:0 -S 11 -o f.msk default || die "mkmodel -P 0.1:0:0"
mkmodel -s -n ./f.msk | grep -v '^##' > f.sum
isometric -m ./d.msk -g knee-flexion -r 0:120:10 -p hip_flexion_r=70 > d.iso || die "isometric (nominal)"
isometric -m ./f.msk -g knee-flexion -r 0:120:10 -p hip_flexion_r=70 > f.iso || die "isometric (perturbed)"
err=$(awk -F'\t' 'FILENAME == ARGV[1] { if (!/^#/) f0[$1] = $3; next }
	FILENAME == ARGV[2] { if (!/^#/) g[$1] = $3 / f0[$1]; next }
	FILENAME == ARGV[3] && /^# / { sub(/^# /, ""); for (i = 1; i <= NF; i++) { h[i] = $i; sub(/\[.*/, "", h[i]) }; nf = NF; next }
	FILENAME == ARGV[3] && !/^#/ { s = 0; for (i = 5; i <= nf; i++) s += g[h[i]] * $i; want[$1] = s; next }
	FILENAME == ARGV[4] && !/^#/ { d = $2 - want[$1]; if (d < 0) d = -d; r = d / (want[$1] > 1 ? want[$1] : 1); if (r > m) m = r; n++ }
	END { if (n != 13) m = 1; printf "%.3g\n", m }' d.sum f.sum d.iso f.iso)
near "$err" 0 1e-6 "-P 0.1:0:0: knee flexion moment = sum of F0 factor x nominal muscle moment (13 angles, relative)"
moved=$(awk -F'\t' 'NR == FNR { if (!/^#/) a[$1] = $2; next } !/^#/ && a[$1] != $2 { n++ } END { print n + 0 }' d.iso f.iso)
[ "$moved" -eq 13 ] || die "the perturbed moments equal the nominal at $((13 - moved)) angles"; pass "the perturbed moments differ at all 13 angles"
