# SPDX-License-Identifier: BSD-2-Clause
# Malformed tables: each gives a message with file:line[:col] and exit 1, and
# leaves no output file behind.
. "$TESTDIR/../lib.sh"
src="$MSK_SHAREDIR/models/default"
fresh() { rm -rf m out.msk; cp -R "$src" m; }
# bad number: first data row of muscles.tsv, lopt column
fresh
awk -F'\t' -v OFS='\t' '/^#/ { print; next } !done { $3 = "1.5x"; done = 1 } { print }' "$src/muscles.tsv" > m/muscles.tsv
line=$(grep -n '1.5x' m/muscles.tsv | cut -d: -f1)
expect_fail 1 "m/muscles.tsv:$line:3: column 'lopt\[cm\]': bad number '1.5x'" mkmodel -o out.msk m
[ ! -e out.msk ] || die "output file left behind"; pass "no output file after an error"
ls | grep -q 'out.msk.tmp' && die "temporary file left behind"
# NaN where a number is needed
fresh
awk -F'\t' -v OFS='\t' '/^#/ { print; next } !done { $2 = "NaN"; done = 1 } { print }' "$src/bodies.tsv" > m/bodies.tsv
line=$(grep -n 'NaN' m/bodies.tsv | cut -d: -f1)
expect_fail 1 "m/bodies.tsv:$line:2: " mkmodel -o out.msk m
[ ! -e out.msk ] || die "output file left behind"
# missing column
fresh
awk -F'\t' -v OFS='\t' '/^##/ { print; next } { s = ""; for (i = 1; i <= NF; i++) if (i != 8) s = s (i > 1 ? OFS : "") $i; print s }' "$src/muscles.tsv" > m/muscles.tsv
expect_fail 1 "m/muscles.tsv:[0-9]*: missing column 'f0'" mkmodel -o out.msk m
# unknown body in a path
fresh
awk -F'\t' -v OFS='\t' '/^#/ { print; next } !done { $3 = "femurx_r"; done = 1 } { print }' "$src/paths.tsv" > m/paths.tsv
line=$(grep -n 'femurx_r' m/paths.tsv | cut -d: -f1)
expect_fail 1 "m/paths.tsv:$line:3: unknown body 'femurx_r'" mkmodel -o out.msk m
# duplicate muscle
fresh
{ cat "$src/muscles.tsv"; grep -v '^#' "$src/muscles.tsv" | head -1; } > m/muscles.tsv
line=$(wc -l < m/muscles.tsv)
expect_fail 1 "m/muscles.tsv:$line:1: duplicate muscle" mkmodel -o out.msk m
# non-positive force
fresh
awk -F'\t' -v OFS='\t' '/^#/ { print; next } !done { $8 = "-3"; done = 1 } { print }' "$src/muscles.tsv" > m/muscles.tsv
expect_fail 1 "maximum isometric force must be positive" mkmodel -o out.msk m
# maximum MT length shorter than slack + fibre
fresh
awk -F'\t' -v OFS='\t' '/^#/ { print; next } !done { $5 = "5"; done = 1 } { print }' "$src/muscles.tsv" > m/muscles.tsv
expect_fail 1 "maximum MT length .* is shorter than slack + fibre length" mkmodel -o out.msk m
# ligament zero-load length: reference strain -1 makes l0 infinite
fresh
awk -F'\t' -v OFS='\t' '/^#/ { print; next } !done { $4 = "-1"; done = 1 } { print }' "$src/ligaments.tsv" > m/ligaments.tsv
expect_fail 1 "zero-load length" mkmodel -o out.msk m
# unknown unit
fresh
sed '0,/^# /s/lopt\[cm\]/lopt[furlong]/' "$src/muscles.tsv" > m/muscles.tsv
expect_fail 1 "unknown unit 'furlong'" mkmodel -o out.msk m
# a wrap surface on a body the path never reaches: put the psoas wrap on calcn_r
fresh
awk -F'\t' -v OFS='\t' '/^#/ { print; next } $1 == "PS_at_brim_r" { $3 = "calcn_r" } { print }' "$src/wraps.tsv" > m/wraps.tsv
expect_fail 1 "wrap surface PS_at_brim_r is on body calcn_r, which the path never reaches" mkmodel -o out.msk m
# a missing table
fresh
rm m/joints.tsv
expect_fail 1 "m/joints.tsv: cannot open" mkmodel -o out.msk m
# F0 against PCSA x specific tension: a warning, not an error
fresh
awk -F'\t' -v OFS='\t' '/^#/ { print; next } $1 == "fdl_r" { $8 = "2274.4" } { print }' "$src/muscles.tsv" > m/muscles.tsv
mkmodel -o out.msk m 2> err.txt || die "warning case failed: $(cat err.txt)"
grep -q "fdl_r: F0 2274.4 N differs from PCSA x 31.8 N/cm^2 = 274.4 N" err.txt || die "no F0 warning: $(cat err.txt)"
pass "F0 vs PCSA warning"
# usage errors
expect_fail 2 "usage: mkmodel" mkmodel -Z
expect_fail 2 "usage: mkmodel" mkmodel
# write error
expect_fail 1 "write error" sh -c 'mkmodel default > /dev/full'
# -o onto a device writes to the device, never renames over it
expect_fail 1 "/dev/full: write" mkmodel -o /dev/full default
[ -c /dev/full ] || die "/dev/full is no longer a character device"; pass "/dev/full still a device"
mkmodel -o /dev/null default || die "-o /dev/null failed"
[ -c /dev/null ] || die "/dev/null is no longer a character device"; pass "-o /dev/null writes to the device"
