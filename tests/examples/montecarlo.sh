# SPDX-License-Identifier: BSD-2-Clause
# examples/experiments/montecarlo: the Monte Carlo Makefile at reduced size
# (3 seeds, knee at 5-degree steps).  Same seeds: byte-identical tables
# under -j3 and -j1; other seeds: other draws; SD 0: every draw is the
# nominal model (SD 0, mean = nominal); the nominal row is Table 9's knee
# flexion peak (paper 130 N m at 58 deg) and the README's Fig. 15 pipeline;
# the summary's mean and SD agree with a one-pass recomputation.
. "$TESTDIR/../lib.sh"
MK="$TESTDIR/../../examples/experiments/montecarlo/Makefile"
mc() { out=$1; shift; make -s -f "$MK" BIN="$MSK_BIN" OUT="$out" ISO_STEP=5 DUR=0.8 "$@"; }
mc a -j3 "SEEDS=1 2 3" || die "make -j3"
mc b -j1 "SEEDS=1 2 3" || die "make -j1"
cmp a/summary.tsv b/summary.tsv && cmp a/runs.tsv b/runs.tsv || die "-j3 and -j1 differ"
pass "seeds 1 2 3 under -j3 and -j1: byte-identical runs and summary"
mc c -j3 "SEEDS=4 5 6" || die "make seeds 4 5 6"
grep -v '^nominal' a/runs.tsv | grep -v '^#' | cut -f2- > a.rows
grep -v '^nominal' c/runs.tsv | grep -v '^#' | cut -f2- > c.rows
[ "$(sort -u a.rows c.rows | wc -l)" -eq 6 ] || die "seeds 4 5 6 repeat a draw of 1 2 3"; pass "seeds 4 5 6: six distinct runs"
cmp -s a/summary.tsv c/summary.tsv && die "other seeds, the same summary"; pass "other seeds, another summary"
[ "$(grep -c '^knee_flexion_peak\[N\*m\]	3	' a/summary.tsv)" -eq 1 ] || die "no n = 3 row: $(cat a/summary.tsv)"
pass "summary over n = 3 models"
# the nominal model: Table 9 (paper: knee flexion 130 N m at 58 deg, hip 70)
nom=$(awk -F'\t' '$1 == "nominal"' a/runs.tsv)
near "$(echo "$nom" | cut -f2)" 130 5 "nominal knee flexion peak vs Table 9's 130 N m"
near "$(echo "$nom" | cut -f3)" 58 5 "nominal knee flexion peak angle vs Table 9's 58 deg (5-deg grid)"
fesgen -g hip-flexion -t 0.8 | simulate -s time,hip_flexion_r > fig15.tsv || die "Fig. 15 pipeline"
near "$(echo "$nom" | cut -f4)" "$(awk -v col=hip_flexion_r -f "$TESTDIR/../../examples/experiments/peak.awk" fig15.tsv | cut -f1)" 1e-9 \
	"nominal Fig. 15 peak = fesgen | simulate (all 88 muscles)"
# the perturbation moves the figures: 10 % SDs spread the peaks
sd=$(awk -F'\t' '$1 == "fig15_peak_hip_flexion[deg]" { print $4 }' a/summary.tsv)
awk -v s="$sd" 'BEGIN { exit !(s > 0.5) }' || die "Fig. 15 peak SD $sd deg over 3 perturbed models"; pass "Fig. 15 peak SD $sd deg > 0.5"
# mean and SD against a one-pass recomputation from runs.tsv
awk -F'\t' '!/^#/ && $1 != "nominal" { n++; for (i = 2; i <= 5; i++) { s[i] += $i; q[i] += $i * $i } }
	END { for (i = 2; i <= 5; i++) printf "%.12g\t%.12g\n", s[i] / n, sqrt((q[i] - s[i] * s[i] / n) / (n - 1)) }' a/runs.tsv > one.txt
grep -v '^#' a/summary.tsv | cut -f3,4 > two.txt
paste one.txt two.txt | awk -F'\t' '{ for (k = 1; k <= 2; k++) { d = $k - $(k + 2); if (d < 0) d = -d; if (d > 1e-7 * (1 + ($k < 0 ? -$k : $k))) bad++ } } END { exit bad > 0 }' ||
	die "mean/SD differ from the recomputation: $(paste one.txt two.txt)"
pass "mean and SD of the 4 quantities = a one-pass recomputation"
# SD 0: all draws nominal
mc z -j3 "SEEDS=1 2" SD=0 || die "make SD=0"
awk -F'\t' '!/^#/ && ($4 != 0 || $3 != $7) { bad++ } END { exit bad > 0 }' z/summary.tsv || die "SD 0: $(cat z/summary.tsv)"
pass "SD 0: every quantity's SD 0 and mean = nominal"
