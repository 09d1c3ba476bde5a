# SPDX-License-Identifier: BSD-2-Clause
# errors.sh -- invdyn: usage errors (exit 2) and bad input (exit 1, with
# file:line or the option, and no output file): loads that do not cover the
# motion, an ExternalLoads body the model lacks, a cut-off above Nyquist,
# NaN in the motion and in the loads, a motion missing a coordinate,
# malformed XML, /dev/full.
. "$TESTDIR/../lib.sh"
invdyn -h > h.txt && grep -q "^usage: invdyn" h.txt && grep -q "example" h.txt || die "-h"
pass "-h"
invdyn -V | grep -q "^invdyn (msk)" || die "-V"
pass "-V"
expect_fail 2 "usage:" invdyn -k
expect_fail 2 "exclude each other" invdyn -x a.xml -y b.tsv m.tsv
expect_fail 2 "-D goes with -x" invdyn -D a.mot m.tsv
expect_fail 2 "go with -S" invdyn -a 0.3 m.tsv
expect_fail 2 "-a: a number in \[0, 1\]" invdyn -S -a 1.5 m.tsv
expect_fail 2 "-t: T0:T1" invdyn -t 2:1 m.tsv
expect_fail 2 "-f: a cut-off > 0" invdyn -f 0 m.tsv
# a valid motion: 60 Hz, 1 s, at rest
awk 'BEGIN { n = split("hip_flexion hip_adduction hip_rotation knee_angle ankle_angle subtalar_angle mtp_angle", c, " ")
	printf "# time[s]\tpelvis_tilt[deg]\tpelvis_list[deg]\tpelvis_rotation[deg]\tpelvis_tx[m]\tpelvis_ty[m]\tpelvis_tz[m]"
	for (s = 0; s < 2; s++) for (i = 1; i <= n; i++) printf "\t%s_%s[deg]", c[i], s ? "l" : "r"
	printf "\n"
	for (k = 0; k <= 60; k++) { printf "%.10g\t0\t0\t0\t0\t0.95\t0", k / 60; for (i = 1; i <= 2 * n; i++) printf "\t10"; printf "\n" } }' > m.tsv
invdyn -q m.tsv > /dev/null || die "the valid motion fails"
pass "valid motion runs"
# ground forces over 0..0.5 s only
awk 'BEGIN { print "# time[s]\tground_force_vx[N]\tground_force_vy[N]\tground_force_vz[N]"; for (k = 0; k <= 50; k++) printf "%g\t0\t300\t0\n", k / 100 }' > short.tsv
expect_fail 1 "short.tsv:52: the loads cover 0-0.5 s, not the motion's 0-1 s" invdyn -y short.tsv -o out.tsv m.tsv
[ -e out.tsv ] && die "output file left after an error"
pass "no output file after the error"
invdyn -q -y short.tsv -t 0:0.5 m.tsv > /dev/null || die "-t inside the loads' span"
pass "-t 0:0.5 inside the loads' span runs"
# an ExternalLoads body the model lacks (file:line of the element)
awk 'BEGIN { print "# time[s]\tground_force_vx[N]\tground_force_vy[N]\tground_force_vz[N]"; for (k = 0; k <= 100; k++) printf "%g\t0\t300\t0\n", k / 100 }' > long.tsv
printf '<?xml version="1.0"?>\n<OpenSimDocument Version="40000">\n<ExternalLoads name="x">\n<objects>\n<ExternalForce name="f1">\n<applied_to_body>calcn_x</applied_to_body>\n<force_identifier>ground_force_v</force_identifier>\n</ExternalForce>\n</objects>\n<datafile>long.tsv</datafile>\n</ExternalLoads>\n</OpenSimDocument>\n' > body.xml
expect_fail 1 "body.xml:6: ExternalForce 'f1': applied_to_body 'calcn_x' is not a body of model 'default'" invdyn -x body.xml -o out.tsv m.tsv
[ -e out.tsv ] && die "output file left"
sed 's/calcn_x/calcn_r/; s/ground_force_v</nosuch_v</' body.xml > col.xml
expect_fail 1 "long.tsv:1: missing column 'nosuch_vx' (the force of ExternalForce 'f1', col.xml:5)" invdyn -x col.xml m.tsv
printf '<?xml version="1.0"?>\n<OpenSimDocument>\n<ExternalLoads>\n<objects>\n' > trunc.xml
expect_fail 1 "trunc.xml:5:1: Premature end of data" invdyn -x trunc.xml m.tsv
# an external entity is neither fetched nor expanded
printf 'SECRET-%s\n' "$$" > secret.txt
printf '<?xml version="1.0"?>\n<!DOCTYPE d [<!ENTITY e SYSTEM "file://%s/secret.txt">]>\n<OpenSimDocument><ExternalLoads><objects>\n<ExternalForce name="f"><applied_to_body>&e;</applied_to_body><force_identifier>ground_force_v</force_identifier></ExternalForce>\n</objects><datafile>long.tsv</datafile></ExternalLoads>\n</OpenSimDocument>\n' "$PWD" > ent.xml
expect_fail 1 "ent.xml:4: ExternalForce 'f' has no <applied_to_body>" invdyn -x ent.xml m.tsv
grep -q SECRET err.txt && die "the external entity was expanded"
pass "external entity not expanded"
# a cut-off at or above the Nyquist frequency (30 Hz at 60 Hz)
expect_fail 1 "-f 30: cut-off 30 Hz is not below the Nyquist frequency 30 Hz" invdyn -f 30 -o out.tsv m.tsv
[ -e out.tsv ] && die "output file left"
pass "no output file after -f 30"
# NaN in the motion, in the loads
awk -F'\t' -v OFS='\t' 'NR == 12 { $9 = "NaN" } 1' m.tsv > nan.tsv
expect_fail 1 "nan.tsv:12:9: column 'hip_adduction_r\[deg\]': 'NaN' is not a finite number" invdyn -o out.tsv nan.tsv
awk -F'\t' -v OFS='\t' 'NR == 40 { $3 = "nan" } 1' long.tsv > lnan.tsv
expect_fail 1 "lnan.tsv:40:3: column 'ground_force_vy\[N\]'" invdyn -y lnan.tsv -o out.tsv m.tsv
[ -e out.tsv ] && die "output file left"
# a motion missing a model coordinate
cut -f1-10,12- m.tsv > miss.tsv
expect_fail 1 "miss.tsv:1: missing coordinate 'knee_angle_r'" invdyn -o out.tsv miss.tsv
invdyn -q -p knee_angle_r=20 miss.tsv > /dev/null || die "-p holds the missing coordinate"
pass "-p knee_angle_r=20 holds the coordinate the motion lacks"
expect_fail 1 "-X: 'patellofemoral_r_tx' is not an independent coordinate" invdyn -X patellofemoral_r_tx m.tsv
# uneven sampling
awk -F'\t' -v OFS='\t' 'NR == 20 { $1 = $1 + 0.005 } 1' m.tsv > uneven.tsv
expect_fail 1 "uneven.tsv:20:1: time step" invdyn uneven.tsv
# a foot-force prefix that names no body
sed '1s/ground_force_v/x_ground_force_v/g' long.tsv > pre.tsv
expect_fail 1 "which body does prefix 'x_' load" invdyn -y pre.tsv m.tsv
invdyn -q -y pre.tsv -G x_=calcn_l m.tsv > /dev/null || die "-G"
pass "-G x_=calcn_l"
# /dev/full
if [ -w /dev/full ]; then
	expect_fail 1 "write error" invdyn -q -o /dev/full m.tsv
	expect_fail 1 "write error" sh -c 'invdyn -q m.tsv > /dev/full'
fi
