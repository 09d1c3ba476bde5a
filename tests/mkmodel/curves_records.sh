# SPDX-License-Identifier: BSD-2-Clause
# The .msk 'curves' and 'curve' records (msk-model(5)): added to the default
# model's .msk, good ones load and change what isometric computes (and the
# Thelen family with the paper law's own constants changes nothing); bad
# ones are refused by mkmodel -n and by a tool with file:line, exit 1.
. "$TESTDIR/../lib.sh"
src="$MSK_SHAREDIR/models/default.msk"
[ -f "$src" ] || skip "no compiled default model"
end=$(grep -n '^end$' "$src" | cut -d: -f1)
add() { # lines to insert before 'end' -> x.msk; the first inserted line is $end
	awk -v l="$end" -v t="$1" 'NR == l { print t } { print }' "$src" > x.msk
}
refuse() { # LINE PATTERN
	expect_fail 1 "x.msk:$1: .*$2" mkmodel -n ./x.msk
	expect_fail 1 "x.msk:$1: .*$2" isometric -m ./x.msk -j knee_angle_r -r 30:30 -M vasint_r
}
iso() { isometric -m "$1" -j knee_angle_r -r 0:90:30 -M vasint_r -a "$2" 2> err.txt | awk '!/^#/ { print $2 }' | tr '\n' ' '; }
base1=$(iso default 1) base0=$(iso default 0)
[ -n "$base1" ] || die "isometric on the default model: $(cat err.txt)"

add "curves vasint_r thelen 6 0.5 4 0.6 0.033 0.3 1.8"
mkmodel -n ./x.msk 2> err.txt || die "Thelen record with the paper's constants refused: $(cat err.txt)"
[ "$(iso ./x.msk 1)" = "$base1" ] && [ "$(iso ./x.msk 0)" = "$base0" ] || die "Thelen with the paper's constants: $(iso ./x.msk 1) vs $base1"
pass "thelen curves with the paper law's constants: the same moments ($base1)"
add "curves vasint_r thelen 6 0.45 5 0.6 0.04 0.25 1.4"
t=$(iso ./x.msk 1)
[ -n "$t" ] && [ "$t" != "$base1" ] || die "OpenSim's Thelen defaults did not change the moments: $t"
pass "thelen curves with OpenSim's defaults: other moments ($t)"
add "curves vasint_r degroote 3 0.6 0.049 1"
t=$(iso ./x.msk 1); [ -n "$t" ] && [ "$t" != "$base1" ] || die "DeGroote curves: $t"
pass "degroote curves load and change the moments ($t)"
add "curves vasint_r millard 22 0.4441 0.73 1.8123 0.8616 0.1 0 0.25 5 0 0.15 1.4 0.6 0.9 0 0.7 0.2 2.857 0.75 0.049 28.06 0.6667 0.5"
mkmodel -n ./x.msk 2> err.txt || die "Millard record refused: $(cat err.txt)"
t=$(iso ./x.msk 1); [ -n "$t" ] && [ "$t" != "$base1" ] || die "Millard curves: $t"
pass "millard curves load and change the moments ($t)"

add "curves vasint_r foo 0";            refuse "$end" "unknown curve family"
add "curves nosuch_r thelen 6 0.5 4 0.6 0.033 0.3 1.8"; refuse "$end" "unknown muscle 'nosuch_r'"
add "curves vasint_r thelen 5 0.5 4 0.6 0.033 0.3"; refuse "$end" "thelen curves take 6 parameters, not 5"
add "curves vasint_r thelen 6 0.5 4 0.6 0.033 0.3 1"; refuse "$end" "muscle vasint_r: thelen curves: Flen outside its range"
add "curves vasint_r millard 22 0.4441 1.2 1.8123 0.8616 0.1 0 0.25 5 0 0.15 1.4 0.6 0.9 0 0.7 0.2 2.857 0.75 0.049 28.06 0.6667 0.5"
refuse "$end" "transition_norm_fiber_length"
add "curve vasint_r fl 2 0 0 1 1";      refuse "$end" "needs the muscle's 'schutte' curves record"
add "curves vasint_r schutte 0
curve vasint_r fl 3 0 0 1 1 2 0
curve vasint_r fpe 3 0 0 1 0 2 1";      refuse "$end" "curve ft: curve missing"
add "curves vasint_r schutte 0
curve vasint_r fl 3 0 0 1 1 2 0
curve vasint_r fpe 3 0 0 1 0 1 1
curve vasint_r ft 2 0 0 0.033 1";       refuse $((end + 2)) "curve knots not strictly increasing"
add "curves vasint_r schutte 0
curve vasint_r fl 1 0 0";               refuse $((end + 1)) "a curve needs 2 to 48 knots"
add "curves vasint_r thelen 6 0.5 4 0.6 0.033 0.3 1.8
curves vasint_r thelen 6 0.5 4 0.6 0.033 0.3 1.8"; refuse $((end + 1)) "duplicate 'curves' record"
