# SPDX-License-Identifier: BSD-2-Clause
# passive.sh -- passive hip flexion moment (paper Fig. 16: -a 0, every muscle crossing
# the hip).  The paper does not give its set-up beyond "passive hip flexion moment,
# Simulink model"; here knee 0 and knee 60 deg.  Expected shape (Riener & Edrich 1999,
# J Biomech 32:539, and any model with stretched antagonists): flexing (> 0) at hip
# extension, small near neutral, extending (< 0) and growing with flexion; with the
# knee flexed the hamstrings slacken, so the extending moment at 90 deg is smaller.
. "$TESTDIR/../lib.sh"
isometric -j hip_flexion_r -r -30:90:5 -a 0 > k0.tsv || die "knee 0"
isometric -j hip_flexion_r -r -30:90:5 -a 0 -p knee_angle_r=60 > k60.tsv || die "knee 60"
at() { awk -F'\t' -v a="$2" '!/^#/ && $1 == a { print $2 }' "$1"; }
awk -v m="$(at k0.tsv -30)" 'BEGIN { exit !(m > 2) }' || die "hip -30, knee 0: $(at k0.tsv -30) N*m, want > 2 (flexing)"
pass "hip -30 deg: flexing passive moment $(at k0.tsv -30) N*m"
awk -v m="$(at k0.tsv 0)" 'BEGIN { exit !(m > -5 && m < 5) }' || die "hip 0: $(at k0.tsv 0)"
pass "hip 0 deg: |passive moment| < 5 N*m ($(at k0.tsv 0))"
awk -v m="$(at k0.tsv 90)" 'BEGIN { exit !(m < -50) }' || die "hip 90 knee 0: $(at k0.tsv 90)"
pass "hip 90 deg, knee 0: extending $(at k0.tsv 90) N*m"
awk -v a="$(at k0.tsv 90)" -v b="$(at k60.tsv 90)" 'BEGIN { exit !(b > a && b < 0) }' || die "knee 60 does not relax the hamstrings"
pass "knee 60 deg: smaller extending moment at hip 90 ($(at k60.tsv 90) vs $(at k0.tsv 90))"
awk -F'\t' '/^#/ { next } n++ && $2 > p + 1e-9 { print $1; exit 1 } { p = $2 }' k0.tsv || die "passive moment not decreasing with hip flexion (knee 0)"
pass "knee 0: passive moment decreases monotonically from -30 to 90 deg"
awk -F'\t' '!/^#/ && ($3 != 0 || $2 != $4) { exit 1 }' k0.tsv || die "a = 0 rows have an active part"
pass "all passive"
