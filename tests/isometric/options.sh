# SPDX-License-Identifier: BSD-2-Clause
# options.sh -- isometric: options, groups, errors, clipping, /dev/full, atomic -o.
. "$TESTDIR/../lib.sh"
isometric -h > h.txt && grep -q "^usage: isometric" h.txt && grep -q "example" h.txt || die "-h"
pass "-h"
isometric -V | grep -q "^isometric (msk)" || die "-V"
pass "-V"
expect_fail 2 "usage:" isometric -x
expect_fail 2 "-j COORD or -g GROUP" isometric
expect_fail 2 "exclude each other" isometric -g knee-flexion -M bflh_r
expect_fail 2 "activation must be a number in \[0, 1\]" isometric -g knee-flexion -a 1.5
expect_fail 2 "activation must be" isometric -g knee-flexion -a x
expect_fail 1 "unknown group 'kneeflexion'" isometric -g kneeflexion
expect_fail 1 "unknown muscle or group 'nosuch_r'" isometric -j knee_angle_r -M bflh_r,nosuch_r
expect_fail 1 "unknown coordinate 'knee'" isometric -j knee -M bflh_r
expect_fail 1 "follows 'knee_angle_r'" isometric -j patellofemoral_r_r3 -M vaslat_r
expect_fail 2 "empty range" isometric -g knee-flexion -r 90:10
expect_fail 2 "expected LO:HI" isometric -g knee-flexion -r 5:x
expect_fail 1 "nothing left" isometric -g knee-flexion -r 130:150
# the bare group name is the right leg; _l works; the group picks its coordinate
isometric -g knee-flexion -r 30:30 > r.tsv && isometric -g knee-flexion_l -r 30:30 > l.tsv || die "-g"
grep -q "^# knee_angle_r\[deg\]" r.tsv && grep -q "^# knee_angle_l\[deg\]" l.tsv || die "group coordinate"
near "$(col l.tsv moment)" "$(col r.tsv moment)" 1e-6 "knee-flexion_l = knee-flexion (mirror) at 30 deg"
isometric -g ankle-plantarflexion -r 0:0 -v > v.tsv 2> v.err || die "-v"
grep -q "^# ankle_angle_r\[deg\]" v.tsv || die "ankle group coordinate"
pass "ankle-plantarflexion sweeps ankle_angle_r"
isometric -g knee-extension -r 30:30 -v 2> v.err > ke.tsv || die "knee-extension"
grep -q "placeholder" v.err || die "-v does not mention the placeholder"
grep -q patlig ke.tsv && die "patlig_r (placeholder) in the output"
pass "knee-extension leaves out the patlig_r placeholder (and says so with -v)"
# clipping
isometric -g knee-flexion -r -10:130:10 > clip.tsv 2> err.txt || die "clip"
grep -q "clipped to 0:120" err.txt || die "clip warning: $(cat err.txt)"
[ "$(col clip.tsv knee_angle_r | wc -l)" -eq 13 ] || die "clipped rows"
pass "range clipped to the limits with a warning"
# activation scales the active part linearly only through the equilibrium: a = 0 has no active part
isometric -g knee-flexion -r 0:120:20 -a 0 > a0.tsv || die "-a 0"
awk -F'\t' '!/^#/ && $3 != 0 { exit 1 }' a0.tsv || die "-a 0: active column not 0"
pass "-a 0: active part exactly 0"
# a muscle list with -c, and a warning for a muscle that does not cross
isometric -j knee_angle_r -M bfsh_r,soleus_r -r 40:40 > w.tsv 2> w.err || die "-M"
grep -q "soleus_r does not cross knee_angle_r" w.err || die "no non-crossing warning"
near "$(col w.tsv soleus_r)" 0 0 "soleus_r moment about the knee is 0"
# /dev/full (stdout only; never -o /dev/full, see tests/momentarm/options.sh), atomic -o
isometric -g knee-flexion > /dev/full 2> err.txt && die "/dev/full: exit 0"
grep -q "write error" err.txt || die "/dev/full: $(cat err.txt)"
pass "stdout on /dev/full: exit 1, write error"
echo keep > o.tsv
isometric -g nosuch -o o.tsv 2> /dev/null && die "bad group succeeded"
[ "$(cat o.tsv)" = keep ] || die "failed run overwrote -o"
isometric -g knee-flexion -r 0:20:10 -o o.tsv || die "-o"
[ "$(col o.tsv moment | wc -l)" -eq 3 ] && [ "$(ls | grep -c 'o.tsv.')" -eq 0 ] || die "-o content or temporary left"
pass "-o atomic"
