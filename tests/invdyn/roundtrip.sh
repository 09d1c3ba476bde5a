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
# Measured: RMS difference 0.245 deg over 0.5 s (0.255 at 0.25 ms: not the
# step but the two models), the largest 1.37 deg in hip rotation at 0.5 s,
# a coordinate with no restoring moment that a small moment difference
# drifts.  Where the difference comes from (measured on the 3-D variant of
# this motion, every coordinate moving): simulate leaves the gyroscopic
# term w x I w out (ODE's gyroscopic mode off, lib/sim_build.c): 5.3 deg
# after 0.5 s without it, 0.38 deg with ODE's term on; the patella's mass
# lumped into the femur at the start pose: 5.7 vs 5.3 deg with a massless
# patella.  Bounds: RMS < 0.5 deg over 0.5 s, every coordinate within
# 0.25 deg over the first 0.1 s (the pipeline: columns, units, signs,
# couplers, sampling; a torque of the wrong sign or unit is tens of
# degrees off within 0.1 s).
. "$TESTDIR/../lib.sh"
nomuscle_model nomus
# q = q0 + A sin(w t + 0.3 i + 1.1 side): mode m the motion, p / w simulate's -p / -w lists
gen() {
	awk -v mode="$1" 'BEGIN {
		n = split("hip_flexion hip_adduction hip_rotation knee_angle ankle_angle subtalar_angle mtp_angle", c, " ")
		split("20 -5 0 40 -5 0 0", q0, " "); split("25 0 0 30 15 0 0", A, " "); split("4.1 5.3 3.7 6.2 7.1 4.9 5.7", w, " ")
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
gen m > motion.tsv
invdyn -m ./nomus -W -f -1 -q motion.tsv > id.tsv 2> id.err || die "invdyn: $(cat id.err)"
# <coord>_moment -> <coord>.torque (the free coordinates: the motion's)
awk -F'\t' 'NR == FNR { if (FNR == 1) { sub(/^# /, ""); for (i = 2; i <= NF; i++) { hm = $i; sub(/\[.*/, "", hm); inm[hm] = 1 } } next }
	/^##/ { next }
	/^#/ { sub(/^# /, ""); n = split($0, h, "\t"); printf "# time[s]"
		for (i = 2; i <= n; i++) if (h[i] ~ /_moment\[/) { nm = h[i]; sub(/_moment\[.*/, "", nm); if (nm in inm) { printf "\t%s.torque[N*m]", nm; keep[i] = 1; nk++ } }
		printf "\n"; next }
	{ printf "%s", $1; for (i = 2; i <= n; i++) if (keep[i]) printf "\t%s", $i; printf "\n" }
	END { if (nk != 14) { print "roundtrip: " nk " torque columns, want 14" > "/dev/stderr"; exit 1 } }' motion.tsv id.tsv > torques.tsv || die "torque table"
simulate -m ./nomus -P -j 0 -r -k 0.001 -d 0.01 -t 0.5 -p "$(gen p)" -w "$(gen w)" -q torques.tsv > fwd.tsv 2> fwd.err || die "simulate: $(cat fwd.err)"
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
simulate -m ./nomus -P -j 0 -r -k 0.001 -d 0.01 -t 0.5 -p "$(gen p)" -w "$(gen w)" -q neg.tsv > fwd.tsv 2> fwd.err || true
set -- $(cmp_upto 0.1)
awk -v x="$2" 'BEGIN { exit !(x > 5) }' || die "negated torques: largest difference only $2 deg over 0.1 s"
pass "negated torques: $2 deg off within 0.1 s (the check can fail)"
