# SPDX-License-Identifier: BSD-2-Clause
# The compiled-model reader applies every rule the table builder does, with
# file:line: each case edits one field of the default model's .msk and
# expects `mkmodel -n` (and a tool that loads the model) to refuse it with
# exit 1.  Before the reader shared lib/valid.c's rules all of these were
# accepted (exit 0) and gave NaN, garbage or an out-of-bounds read.
. "$TESTDIR/../lib.sh"
src="$MSK_SHAREDIR/models/default.msk"
[ -f "$src" ] || skip "no compiled default model"
# edit REC NAME FIELD VALUE: set field FIELD (awk numbering) of the first
# record REC whose second word is NAME; prints the line number changed
edit() {
	awk -v r="$1" -v n="$2" -v f="$3" -v v="$4" -v OFS=' ' '
		!done && $1 == r && ($2 == n || n == "") { $f = v; done = 1; print NR > "line.txt" } { print }' "$src" > x.msk
	cat line.txt
}
refuse() { # LINE PATTERN: mkmodel -n and momentarm both refuse x.msk
	expect_fail 1 "x.msk:$1: .*$2" mkmodel -n ./x.msk
	expect_fail 1 "x.msk:$1: .*$2" momentarm -m ./x.msk -j knee_angle_r -M bflh_r
}
mkmodel -n "$src" 2> err.txt || die "the default model itself is refused: $(cat err.txt)"
pass "the default model passes the reader's rules"

# muscle fields: $6 f0 $7 lopt $8 lts ... $16 amin $17 damping $18 slow_frac $20 u_rec
l=$(edit muscle addbrev_r 20 0);     refuse "$l" "muscle addbrev_r: u_rec 0 must be in (0, 1]"
l=$(edit muscle addbrev_r 18 1.5);   refuse "$l" "slow_frac 1.5 must be in \[0, 1\]"
l=$(edit muscle addbrev_r 16 1.2);   refuse "$l" "amin 1.2 must be in \[0, 1)"
l=$(edit muscle addbrev_r 17 -0.1);  refuse "$l" "damping -0.1 must not be negative"
l=$(edit muscle addbrev_r 8 0);      refuse "$l" "tendon slack length must be positive"
l=$(edit muscle addbrev_r 6 1e308);  refuse "$l" "maximum isometric force must be positive and at most"
# the full digits of a value just outside its range, not a %g-rounded "1"
l=$(edit muscle addbrev_r 20 1.0000001); refuse "$l" "u_rec 1.0000001 must be in (0, 1\]"
# coordinates: default outside the range, range at 1e308, a duplicate
# record, a record missing (the ODE world build read out of bounds)
l=$(edit coord knee_angle_r 7 3);    refuse "$l" "coordinate knee_angle_r: default 3 outside its range"
l=$(edit coord knee_angle_r 5 -1e308); refuse "$l" "coordinate knee_angle_r: range -1e+308 rad is not physically meaningful"
grep -n '^coord knee_angle_r ' "$src" | head -1 > l.txt
l=$(cut -d: -f1 l.txt)
awk -v l="$l" '{ print } NR == l { print }' "$src" > x.msk
refuse $((l + 1)) "duplicate 'coord' record for knee_angle_r (first on line $l)"
cl=$(grep -n '^coordname knee_angle_r$' "$src" | cut -d: -f1)
grep -v '^coord knee_angle_r ' "$src" > x.msk
refuse "$cl" "coordinate knee_angle_r has no 'coord' record"
# a path point and gravity at 1e308, a body mass at 1e308
l=$(edit point pelvis 3 1e308);      refuse "$l" "path point 1e+308 m is not physically meaningful"
l=$(edit gravity "" 3 1e308);        refuse "$l" "gravity 1e+308 m/s^2 out of range"
l=$(edit body femur_r 3 1e308);      refuse "$l" "body femur_r: mass 1e+308 kg must be in \[0, 1000\] kg"
l=$(edit body femur_r 7 -0.1);       refuse "$l" "body femur_r: inertia Ixx -0.1 kg\*m^2"
# a hinge whose axis function has scale 0 (ODE aborted on its zero axis):
# the axis record of ankle_angle_r; the error names the joint's line
al=$(grep -n '^axis 0 .* ankle_angle_r linear 1 ' "$src" | head -1 | cut -d: -f1)
awk -v l="$al" 'NR == l { sub(/ankle_angle_r linear 1 /, "ankle_angle_r linear 0 ") } { print }' "$src" > x.msk
refuse $((al - 1)) "joint ankle_r: axis 1: the function of coordinate ankle_angle_r is constant (scale 0)"
# a ligament stiffness that is negative
l=$(edit ligament aACL_r 5 -1500);   refuse "$l" "ligament aACL_r: stiffness -1500 N must be positive"
# the format line: "1abc" is not version 1
sed '1s/.*/msk-model 1abc/' "$src" > x.msk
refuse 1 "model format 1abc not supported"
# text after "end"
{ cat "$src"; echo "body extra 1 0 0 0 1 1 1 0 0 0"; } > x.msk
refuse "$(($(wc -l < "$src") + 1))" "text after 'end'"
# a model-wide check (a wrap surface on a body the path never reaches): the
# message names the file given, not the folder the model was built from
awk '$1 == "wrap" && $2 == "PS_at_brim_r" { $4 = "calcn_r" } { print }' "$src" > x.msk
expect_fail 1 "^mkmodel: ./x.msk: muscle .* wrap surface PS_at_brim_r is on body calcn_r" mkmodel -n ./x.msk
grep -q "share/models/default" err.txt && die "message names the source folder: $(cat err.txt)"
pass "the message names ./x.msk"
# the written model reads back bit for bit
mkmodel -n "$src" -o /dev/null && mkmodel -o y.msk "$src" && cmp -s y.msk "$src" || die "round trip differs"
pass "round trip of the default model"

# the table builder applies the same rules (lib/valid.c), at file:line:column
tab="$MSK_SHAREDIR/models/default"
rm -rf m; cp -R "$tab" m
awk -F'\t' -v OFS='\t' '/^#/ { print; next } $1 == "femur_r" { $2 = "1e308" } { print }' "$tab/bodies.tsv" > m/bodies.tsv
l=$(grep -n '^femur_r' m/bodies.tsv | cut -d: -f1)
expect_fail 1 "m/bodies.tsv:$l:2: body femur_r: mass 1e+308 kg must be in \[0, 1000\] kg" mkmodel -n m
rm -rf m; cp -R "$tab" m
awk -F'\t' -v OFS='\t' '/^#/ { print; next } !done { $4 = "1e308"; done = 1 } { print }' "$tab/paths.tsv" > m/paths.tsv
l=$(grep -n '1e308' m/paths.tsv | cut -d: -f1)
expect_fail 1 "m/paths.tsv:$l:4: path point 1e+308 m is not physically meaningful" mkmodel -n m
rm -rf m; cp -R "$tab" m
awk -F'\t' -v OFS='\t' '/^#/ { print; next } !done { $2 = "1.5"; done = 1 } { print }' "$tab/fibres.tsv" > m/fibres.tsv
l=$(grep -n '	1.5	' m/fibres.tsv | head -1 | cut -d: -f1)
expect_fail 1 "m/fibres.tsv:$l:2: muscle .*: slow_frac 1.5 must be in \[0, 1\]" mkmodel -n m
