# SPDX-License-Identifier: BSD-2-Clause
# roundtrip.sh -- invdyn -> simulate: the joint moments inverse dynamics
# computes from a motion, fed back to the forward simulation as external
# joint torques (<coord>.torque[N*m] columns), give the motion back.  Two
# independent dynamics meet here: invdyn's recursive Newton-Euler on the
# model's tree (coupled knee and patella through their couplers) and
# simulate's ODE bodies and joints.  The model is the default one without
# muscles and ligaments (their passive forces are not in invdyn's moments),
# simulate with no passive joint moments (-P) and no joint damping (-j 0),
# pelvis fixed (invdyn -W).  The motion: sines on hip flexion (25 deg),
# knee (30) and ankle (15) of both legs, the other coordinates held by their
# own torques; 1 kHz samples, no filter; simulate at 1 ms from the motion's
# initial posture and speeds (closed form).
# Measured: RMS difference 0.168 deg over 0.5 s (0.245 before the
# gyroscopic term was in; 0.255 at 0.25 ms without it: not the
# step but the two models), the largest 1.37 deg in hip rotation at 0.5 s,
# a coordinate with no restoring moment that a small moment difference
# drifts.  Where the difference comes from (measured on the 3-D variant of
# this motion, every coordinate moving): simulate left the gyroscopic
# term w x I w out until lib/sim.c's sim_gyro (ODE's gyroscopic mode off,
# lib/sim_build.c): 5.3 deg after 0.5 s without it, 0.38 deg with ODE's
# term on (the 3-D case at the end of this test); the patella's mass
# lumped into the femur at the start pose: 5.7 vs 5.3 deg with a massless
# patella.  Bounds: RMS < 0.5 deg over 0.5 s, every coordinate within
# 0.25 deg over the first 0.1 s (the pipeline: columns, units, signs,
# couplers, sampling; a torque of the wrong sign or unit is tens of
# degrees off within 0.1 s).
. "$TESTDIR/../lib.sh"
nomuscle_model nomus
# q = q0 + A sin(w t + 0.3 i + 1.1 side): mode m the motion, p / w simulate's -p / -w lists;
# A from $AMP (hip flexion, adduction, rotation, knee, ankle, subtalar, mtp)
gen() {
	awk -v mode="$1" -v amp="${AMP:-25 0 0 30 15 0 0}" 'BEGIN {
		n = split("hip_flexion hip_adduction hip_rotation knee_angle ankle_angle subtalar_angle mtp_angle", c, " ")
		split("20 -5 0 40 -5 0 0", q0, " "); split(amp, A, " "); split("4.1 5.3 3.7 6.2 7.1 4.9 5.7", w, " ")
		if (mode != "m") {
			sep = ""
			for (s = 0; s < 2; s++) for (i = 1; i <= n; i++) {
				ph = 0.3 * i + 1.1 * s
				printf "%s%s_%s=%.12g", sep, c[i], s ? "l" : "r", mode == "p" ? q0[i] + A[i] * sin(ph) : A[i] * w[i] * cos(ph)
				sep = ","
			}
			printf "\n"; exit
		}
		printf "# time[s]"
		for (s = 0; s < 2; s++) for (i = 1; i <= n; i++) printf "\t%s_%s[deg]", c[i], s ? "l" : "r"
		printf "\n"
		for (k = 0; k <= 600; k++) {
			t = k / 1000; printf "%.10g", t
			for (s = 0; s < 2; s++) for (i = 1; i <= n; i++) printf "\t%.12g", q0[i] + A[i] * sin(w[i] * t + 0.3 * i + 1.1 * s)
			printf "\n"
		}
	}'
}
# torques.tsv from id.tsv: <coord>_moment -> <coord>.torque, the
# coordinates motion.tsv moves (14 of them)
torque_table() {
	awk -F'\t' 'NR == FNR { if (FNR == 1) { sub(/^# /, ""); for (i = 2; i <= NF; i++) { hm = $i; sub(/\[.*/, "", hm); inm[hm] = 1 } } next }
		/^##/ { next }
		/^#/ { sub(/^# /, ""); n = split($0, h, "\t"); printf "# time[s]"
			for (i = 2; i <= n; i++) if (h[i] ~ /_moment\[/) { nm = h[i]; sub(/_moment\[.*/, "", nm); if (nm in inm) { printf "\t%s.torque[N*m]", nm; keep[i] = 1; nk++ } }
			printf "\n"; next }
		{ printf "%s", $1; for (i = 2; i <= n; i++) if (keep[i]) printf "\t%s", $i; printf "\n" }
		END { if (nk != 14) { print "roundtrip: " nk " torque columns, want 14" > "/dev/stderr"; exit 1 } }' motion.tsv id.tsv > torques.tsv
}
gen m > motion.tsv
invdyn -m ./nomus -W -f -1 -q motion.tsv > id.tsv 2> id.err || die "invdyn: $(cat id.err)"
torque_table || die "torque table"
simulate -m ./nomus -P -j 0 -T -k 0.001 -d 0.01 -t 0.5 -p "$(gen p)" -w "$(gen w)" -q torques.tsv > fwd.tsv 2> fwd.err || die "simulate: $(cat fwd.err)"
# RMS over all coordinates and rows up to T, and the largest difference (deg)
cmp_upto() {
	awk -F'\t' -v T="$1" '/^##/ { next }
		/^#/ { sub(/^# /, ""); n = split($0, h, "\t"); for (i = 1; i <= n; i++) col[FILENAME, h[i]] = i; if (NR == FNR) { nm = n; for (i = 2; i <= n; i++) mh[i] = h[i] } next }
		NR == FNR { k = sprintf("%.4f", $1); for (i = 2; i <= NF; i++) q[k, i] = $i; next }
		$1 > T + 1e-9 { next }
		{ k = sprintf("%.4f", $1); if (!((k, 2) in q)) next; rows++
		  for (i = 2; i <= nm; i++) { j = col[FILENAME, mh[i]]; if (!j) { print "no column " mh[i] > "/dev/stderr"; exit 1 }
		    d = $j - q[k, i]; ss += d * d; ns++; if (d < 0) d = -d; if (d > mx) { mx = d; wc = mh[i]; wt = $1 } } }
		END { if (rows < 10 * T) exit 1; printf "%.6g %.6g %s %s\n", sqrt(ss / ns), mx, wc, wt }' motion.tsv fwd.tsv
}
set -- $(cmp_upto 0.5)
[ $# -eq 4 ] || die "no comparison over 0.5 s"
awk -v r="$1" 'BEGIN { exit !(r < 0.5) }' || die "round trip over 0.5 s: RMS $1 deg (bound 0.5; largest $2 deg, $3 at $4 s)"
pass "invdyn -> simulate: the motion back within RMS $1 deg over 0.5 s (bound 0.5; largest $2 deg, $3 at $4 s)"
set -- $(cmp_upto 0.1)
awk -v x="$2" 'BEGIN { exit !(x < 0.25) }' || die "round trip over 0.1 s: largest difference $2 deg ($3 at $4 s; bound 0.25)"
pass "invdyn -> simulate: every coordinate within $2 deg over the first 0.1 s (bound 0.25; RMS $1 deg)"
# the same torques negated: far off (the comparison can fail)
awk -F'\t' -v OFS='\t' '/^#/ { print; next } { for (i = 2; i <= NF; i++) $i = -$i; print }' torques.tsv > neg.tsv
simulate -m ./nomus -P -j 0 -T -k 0.001 -d 0.01 -t 0.5 -p "$(gen p)" -w "$(gen w)" -q neg.tsv > fwd.tsv 2> fwd.err || true
set -- $(cmp_upto 0.1)
awk -v x="$2" 'BEGIN { exit !(x > 5) }' || die "negated torques: largest difference only $2 deg over 0.1 s"
pass "negated torques: $2 deg off within 0.1 s (the check can fail)"
# The 3-D motion: every coordinate moving (hip adduction, rotation,
# subtalar and mtp too), the bodies turning about more than one axis, so
# Euler's gyroscopic torque -w x (I w) matters (lib/sim.c, sim_gyro).
# simulate at h = 1, 0.5, 0.25 ms: the step error e(h) = C h^p makes
# d1 = |x_1 - x_0.25| and d2 = |x_0.5 - x_0.25| (RMS over all coordinates
# and rows) d1 / d2 = 3 (p = 1) or 5 (p = 2); measured 3.0 (0.102 and
# 0.034 deg: first order, the torque
# table sampled at 1 kHz and first order elsewhere: the same with ODE's
# own gyroscopic term).  The limit h -> 0 (Richardson, p = 1:
# x_0.25 - (x_0.5 - x_0.25)) against the ID motion: RMS 0.21 deg; with the
# gyroscopic term left out 1.35 deg (RMS 1.29 at 1 ms, 8.1 deg largest at
# 0.25 ms).  Bounds: d1 / d2 > 1.8 (converges), limit RMS < 0.4 deg.
AMP="25 10 15 30 15 10 10"; export AMP
gen m > motion.tsv
invdyn -m ./nomus -W -f -1 -q motion.tsv > id.tsv 2> id.err || die "invdyn 3-D: $(cat id.err)"
torque_table || die "3-D torque table"
for k in 0.001 0.0005 0.00025; do
	simulate -m ./nomus -P -j 0 -T -k $k -d 0.01 -t 0.5 -p "$(gen p)" -w "$(gen w)" -q torques.tsv > fwd$k.tsv 2> fwd.err || die "simulate 3-D, h = $k: $(cat fwd.err)"
done
# d1 d2 and the limit's RMS against the motion, over the rows all have
set -- $(awk -F'\t' '/^##/ { next }
	/^#/ { f++; sub(/^# /, ""); n = split($0, h, "\t"); for (i = 2; i <= n; i++) if (h[i] ~ /_[rl]\[deg\]$/) c[f, h[i]] = i; if (f == 1) { nm = n; for (i = 2; i <= n; i++) mh[i] = h[i] } next }
	{ k = sprintf("%.4f", $1); for (i = 2; i <= NF; i++) x[f, k, i] = $i; t[k] = 1 }
	END { for (k in t) { if (!((4, k, 2) in x) || !((1, k, 2) in x)) continue; rows++
		for (i = 2; i <= nm; i++) { if (!((2, mh[i]) in c)) continue; a = x[2, k, c[2, mh[i]]]; b = x[3, k, c[3, mh[i]]]; d = x[4, k, c[4, mh[i]]]
			s1 += (a - d) ^ 2; s2 += (b - d) ^ 2; e = d - (b - d) - x[1, k, i]; se += e * e; ns++ } }
		if (rows < 50 || !ns) exit 1; printf "%.6g %.6g %.6g\n", sqrt(s1 / ns), sqrt(s2 / ns), sqrt(se / ns) }' motion.tsv fwd0.001.tsv fwd0.0005.tsv fwd0.00025.tsv)
[ $# -eq 3 ] || die "3-D: no comparison"
awk -v a="$1" -v b="$2" 'BEGIN { exit !(b > 0 && a / b > 1.8) }' || die "3-D round trip: no step convergence: |x_1 - x_0.25| $1, |x_0.5 - x_0.25| $2 deg RMS"
pass "3-D round trip: step convergence, RMS |x_1ms - x_0.25ms| $1 deg, |x_0.5ms - x_0.25ms| $2 deg (ratio > 1.8)"
awk -v e="$3" 'BEGIN { exit !(e < 0.4) }' || die "3-D round trip: the limit h -> 0 is RMS $3 deg from the ID motion (bound 0.4; without the gyroscopic term 1.35)"
pass "3-D round trip: the limit h -> 0 within RMS $3 deg of the ID motion over 0.5 s (bound 0.4; 1.35 without the gyroscopic term)"
