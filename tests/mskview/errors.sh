# SPDX-License-Identifier: BSD-2-Clause
# mskview: bad input and bad usage (no browser needed): a motion whose
# columns are not the model's is refused with every such column named, exit 1;
# nothing half-written is left behind.
. "$TESTDIR/../lib.sh"
printf '# time[s]\thip_flexion_r[deg]\tknee_angle_r[deg]\n0\t0\t0\n0.1\t10\t5\n' > ok.tsv
printf '# time[s]\thip_flexion_r[deg]\tshoulder_elv[deg]\telbow_flexion[deg]\n0\t0\t0\t0\n' > other.tsv
expect_fail 1 "other.tsv:1: 2 columns match nothing in model 'default': 'shoulder_elv', 'elbow_flexion'" mskview -o out.html other.tsv
[ -e out.html ] && die "out.html written for a refused motion"
pass "no page for a refused motion"
printf '# time[s]\tarm_flex_r[deg]\n0\t0\n' > none.tsv
expect_fail 1 "'arm_flex_r'" mskview -o out.html none.tsv
printf '# time[s]\thip_flexion_r[deg]\n0\t0\n0.1\tNaN\n' > nan.tsv
expect_fail 1 "nan.tsv:3" mskview -o out.html nan.tsv
printf '# time[s]\thip_flexion_r[deg]\n0\t0\n0.1\t1\t2\n' > ragged.tsv
expect_fail 1 "ragged.tsv:3" mskview -o out.html ragged.tsv
printf '# time[s]\thip_flexion_r\n0\t0\n' > nounit.tsv
expect_fail 1 "hip_flexion_r" mskview -o out.html nounit.tsv
[ -e out.html ] && die "out.html written for bad input"
expect_fail 1 "no body 'humerus'" mskview -b pelvis,humerus ok.tsv
expect_fail 1 "frame 7, the motion has 2" mskview -i 7 -o p.png ok.tsv
MSK_CHROMIUM=/nonexistent/chromium expect_fail 1 "no headless Chromium" mskview -i 0 -o p.png ok.tsv
[ -e p.png ] && die "p.png written without a browser"
expect_fail 2 "usage" mskview -i 0 ok.tsv
expect_fail 2 "usage" mskview -P 0 -l memq://
expect_fail 2 "usage" mskview -W 10x10 -i 0 -o p.png ok.tsv
expect_fail 2 "usage" mskview -l memq:// ok.tsv
expect_fail 2 "usage" mskview -Z
mskview -h > h.txt || die "-h exit $?"
grep -q '^usage: mskview' h.txt || die "-h prints no usage"
pass "-h: usage on stdout, exit 0"
# a good motion: a page with three.js and the frames inside, nothing loaded from elsewhere
mskview -o out.html ok.tsv 2> err.txt || die "mskview ok.tsv: $(cat err.txt)"
grep -q 'var MSK = {live:0' out.html || die "no data object in the page"
grep -q 'REVISION' out.html || die "three.js is not inside the page"
grep -Eq '<script[^>]+src=|<link[^>]+href=' out.html && die "the page refers to outside files"
pass "a self-contained page"
mskview -b pelvis ok.tsv > b.tsv || die "-b"
near "$(col b.tsv pelvis.y | head -1)" 0.95 1e-12 "pelvis origin at the ground_pelvis weld's 0.95 m (joints.tsv)"
