# SPDX-License-Identifier: BSD-2-Clause
# Markers: markers.tsv is compiled into the model (right side mirrored to the
# left, z -> -z), survives the .msk round trip, and its errors name file:line:col.
. "$TESTDIR/../lib.sh"
src="$MSK_SHAREDIR/models/default"
fresh() { rm -rf m out.msk; cp -R "$src" m; }
mkmodel -o out.msk "$src" 2>err.txt || die "default model: $(cat err.txt)"
n=$(grep -c '^marker ' out.msk)
[ "$n" -eq 39 ] || die "39 markers expected, $n found"; pass "default model: 39 markers"
r=$(awk '$1 == "marker" && $2 == "R.ASIS" { print $6 }' out.msk)
l=$(awk '$1 == "marker" && $2 == "L.ASIS" { print $6 }' out.msk)
b=$(awk '$1 == "marker" && $2 == "L.Knee.Lat" { print $3 }' out.msk)
near "$l" "-$r" 0 "L.ASIS z mirrors R.ASIS z"
[ "$b" = femur_l ] || die "L.Knee.Lat on $b, not femur_l"; pass "L.Knee.Lat mirrored onto femur_l"
mkmodel -s -o /dev/null "$src" > sum.tsv 2>/dev/null
near "$(grep '^## markers' sum.tsv | cut -f2)" 39 0 "summary counts 39 markers"
# round trip: the compiled model read back and written again is the same file
mkmodel -o out2.msk ./out.msk 2>err.txt || die "round trip: $(cat err.txt)"
cmp -s out.msk out2.msk || die "markers do not survive the round trip"; pass "round trip keeps the markers"
# unknown body
fresh
awk -F'\t' -v OFS='\t' '/^#/ { print; next } $1 == "R.Heel" { $2 = "heel_r" } { print }' "$src/markers.tsv" > m/markers.tsv
line=$(grep -n '^R.Heel' m/markers.tsv | cut -d: -f1)
expect_fail 1 "m/markers.tsv:$line:2: unknown body 'heel_r'" mkmodel -o out.msk m
[ ! -e out.msk ] || die "output file left behind"
# bad number and NaN
fresh
awk -F'\t' -v OFS='\t' '/^#/ { print; next } $1 == "R.Heel" { $4 = "0.0x2" } { print }' "$src/markers.tsv" > m/markers.tsv
expect_fail 1 "m/markers.tsv:$line:4: column 'y\[m\]': bad number '0.0x2'" mkmodel -o out.msk m
fresh
awk -F'\t' -v OFS='\t' '/^#/ { print; next } $1 == "R.Heel" { $5 = "NaN" } { print }' "$src/markers.tsv" > m/markers.tsv
expect_fail 1 "m/markers.tsv:$line:5: " mkmodel -o out.msk m
# duplicate marker, marker on ground, bad fixed flag, marker far off its body
fresh
{ cat "$src/markers.tsv"; grep '^R.Heel' "$src/markers.tsv"; } > m/markers.tsv
expect_fail 1 "m/markers.tsv:$(wc -l < m/markers.tsv):1: duplicate marker 'R.Heel'" mkmodel -o out.msk m
fresh
awk -F'\t' -v OFS='\t' '/^#/ { print; next } $1 == "R.Heel" { $2 = "ground" } { print }' "$src/markers.tsv" > m/markers.tsv
expect_fail 1 "m/markers.tsv:$line:2: marker needs a body other than ground" mkmodel -o out.msk m
fresh
awk -F'\t' -v OFS='\t' '/^#/ { print; next } $1 == "R.Heel" { $6 = "maybe" } { print }' "$src/markers.tsv" > m/markers.tsv
expect_fail 1 "m/markers.tsv:$line:6: column 'fixed': expected 0 or 1, found 'maybe'" mkmodel -o out.msk m
fresh
awk -F'\t' -v OFS='\t' '/^#/ { print; next } $1 == "R.Heel" { $3 = "3.5" } { print }' "$src/markers.tsv" > m/markers.tsv
expect_fail 1 "m/markers.tsv:$line:3: marker 'R.Heel' 3.5 m from its body's origin" mkmodel -o out.msk m
# a damaged marker record in a compiled model
mkmodel -o out.msk "$src" 2>/dev/null
sed 's/^marker R.Heel calcn_r/marker R.Heel nobody/' out.msk > bad.msk
line=$(grep -n '^marker R.Heel' bad.msk | cut -d: -f1)
expect_fail 1 "./bad.msk:$line: unknown body 'nobody'" mkmodel -n ./bad.msk
