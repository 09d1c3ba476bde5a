# SPDX-License-Identifier: BSD-2-Clause
# contact.tsv: the 12 spheres in the compiled model (6 per foot, the left
# mirrored), and its errors: file:line:col, exit 1, no output file.
. "$TESTDIR/../lib.sh"
src="$MSK_SHAREDIR/models/default"
fresh() { rm -rf m out.msk; cp -R "$src" m; }
fresh
mkmodel -q -o out.msk m || die "mkmodel failed"
n=$(grep -c '^sphere ' out.msk)
[ "$n" -eq 12 ] || die "12 sphere records, found $n"; pass "12 contact spheres in the model file"
r=$(awk '$1 == "sphere" && $2 == "s3_r" { print $6 }' out.msk)
l=$(awk '$1 == "sphere" && $2 == "s3_l" { print $6 }' out.msk)
b=$(awk '$1 == "sphere" && $2 == "s3_l" { print $3 }' out.msk)
near "$(awk -v a="$r" -v b="$l" 'BEGIN { print a + b }')" 0 1e-15 "s3_l mirrors s3_r in z"
[ "$b" = calcn_l ] || die "s3_l on $b"; pass "s3_l on calcn_l"
row() { awk -F'\t' -v OFS='\t' -v c="$1" -v v="$2" '/^#/ { print; next } !done { $c = v; done = 1 } { print }' "$src/contact.tsv" > m/contact.tsv; }
line=$(grep -n '^s1_r' "$src/contact.tsv" | cut -d: -f1)
fresh; row 4 0.02x
expect_fail 1 "m/contact.tsv:$line:4: column 'y\[m\]': bad number '0.02x'" mkmodel -o out.msk m
[ ! -e out.msk ] || die "output file left behind"; pass "no output file after an error"
fresh; row 2 calcnx_r
expect_fail 1 "m/contact.tsv:$line:2: unknown body 'calcnx_r'" mkmodel -o out.msk m
fresh; row 6 0
expect_fail 1 "m/contact.tsv:$line:6: contact sphere radius must be positive" mkmodel -o out.msk m
fresh; row 6 -0.01
expect_fail 1 "m/contact.tsv:$line:6: contact sphere radius must be positive" mkmodel -o out.msk m
fresh; row 7 NaN
expect_fail 1 "m/contact.tsv:$line:7: " mkmodel -o out.msk m
fresh; row 8 0
expect_fail 1 "m/contact.tsv:$line:8: contact sphere 's1_r': dissipation must be > 0" mkmodel -o out.msk m
fresh; row 9 -0.1
expect_fail 1 "m/contact.tsv:$line:9: contact sphere 's1_r': static friction must be >= 0" mkmodel -o out.msk m
fresh; row 2 ground
expect_fail 1 "m/contact.tsv:$line:2: a contact sphere needs a body other than ground" mkmodel -o out.msk m
fresh; { cat "$src/contact.tsv"; grep '^s2_r' "$src/contact.tsv"; } > m/contact.tsv
expect_fail 1 "m/contact.tsv:$(wc -l < m/contact.tsv):1: duplicate contact sphere 's2_r'" mkmodel -o out.msk m
# a model without contact.tsv has no spheres (and still builds)
fresh; rm m/contact.tsv
mkmodel -q -o out.msk m || die "mkmodel without contact.tsv failed"
[ "$(grep -c '^sphere ' out.msk)" -eq 0 ] || die "spheres without contact.tsv"; pass "no contact.tsv: no spheres"
# a damaged sphere record in the compiled file
mkmodel -q -o out.msk "$src"
sed 's/^sphere s2_r calcn_r \([^ ]*\) \([^ ]*\) \([^ ]*\) [^ ]*/sphere s2_r calcn_r \1 \2 \3 -1/' out.msk > bad.msk
expect_fail 1 "bad.msk:[0-9]*: contact sphere radius must be > 0" momentarm -m ./bad.msk -j knee_angle_r -r 0:1 -M bflh_r
