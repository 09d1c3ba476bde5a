# SPDX-License-Identifier: BSD-2-Clause
# hamner_rra.sh -- invdyn against OpenSim's own generalised forces: the
# Hamner running pipeline in ../shared ships RRA's result for subject02
# (RRA-adjusted model, RRA's kinematics, the actuators' forces): RRA's
# coordinate actuators (and residual actuators) produce exactly the
# accelerations of its output kinematics under the measured ground
# reactions, so inverse dynamics of that motion on that model with those
# loads must give the actuators' moments.  The kinematics are RRA's own
# simulation output (smooth), so no filter (-f -1) as RRA's actuation has
# none; RRA writes them unevenly sampled (steps 0.000998.. and 0.001 s),
# resampled here linearly at 1 ms.  Every coordinate actuator of the file
# (hips, knees, ankles, lumbar, arms) within 0.5 % of its peak moment
# (RMS over 0.75-1.55 s, away from the spline's ends) plus 0.02 N m.
# Skipped without ../shared.
. "$TESTDIR/../lib.sh"
H=$SHARED/reference/opensim/hamner_pipeline
A=$H/outputReference/ResultsRRA/rra_run_1_Actuation_force.sto
K=$H/outputReference/ResultsRRA/rra_run_1_Kinematics_q.sto
[ -f "$A" ] && [ -f "$K" ] && [ -f "$H/External_Loads.xml" ] || skip "no ../shared/reference/opensim/hamner_pipeline"
awk -F'\t' 'hdr < 2 { if ($0 ~ /^endheader/) { hdr = 1; print; next } if (!hdr) { if ($0 !~ /^nRows/) print; next } }
	hdr == 1 { print; hdr = 2; nc = NF; next }
	{ n++; for (i = 1; i <= NF; i++) v[n, i] = $i }
	END { t0 = v[1, 1]; t1 = v[n, 1]; j = 1
		for (k = 0; t0 + k * 0.001 <= t1 + 1e-9; k++) {
			t = t0 + k * 0.001
			while (j < n - 1 && v[j + 1, 1] < t) j++
			w = (t - v[j, 1]) / (v[j + 1, 1] - v[j, 1])
			printf "%.6f", t
			for (i = 2; i <= nc; i++) printf "\t%.10g", v[j, i] + w * (v[j + 1, i] - v[j, i])
			printf "\n"
		} }' "$K" > kin.sto
invdyn -f -1 -m "$H/outputReference/subject02_RRA_Adjusted.osim" -x "$H/External_Loads.xml" -D "$H/subject02_running_grf.mot" \
	kin.sto > id.tsv 2> id.err || die "invdyn on the Hamner RRA result: $(cat id.err)"
awk -F'\t' -v T0=0.75 -v T1=1.55 '
	NR == FNR { if (!h1) { if ($1 == "time") { h1 = 1; for (i = 2; i <= NF; i++) a[i] = $i; na = NF } next }
		if ($1 < T0 || $1 > T1) next
		n++; t[n] = $1; for (i = 2; i <= na; i++) r[n, i] = $i; next }
	/^##/ { next }
	/^#/ { sub(/^# /, ""); m = split($0, h, "\t"); for (i = 2; i <= m; i++) { c = h[i]; sub(/\[.*/, "", c); idx[c] = i } next }
	{ k = sprintf("%.3f", $1); for (i = 2; i <= m; i++) row[k, i] = $i }
	END { for (i = 2; i <= na; i++) {
			c = a[i] "_moment"
			if (!(c in idx)) continue
			ss = 0; pk = 0; cnt = 0
			for (j = 1; j <= n; j++) {
				k = sprintf("%.3f", t[j])
				if (!((k, idx[c]) in row)) continue
				d = row[k, idx[c]] - r[j, i]; ss += d * d; cnt++
				x = r[j, i] < 0 ? -r[j, i] : r[j, i]; if (x > pk) pk = x
			}
			if (cnt < 700) { printf "FAIL %s: %d rows compared\n", a[i], cnt; continue }
			e = sqrt(ss / cnt)
			printf "%s %s RMS difference %.4g N m, RRA peak %.4g N m (%.3f %%, %d rows)\n", e <= 0.005 * pk + 0.02 ? "ok" : "FAIL", a[i], e, pk, 100 * e / pk, cnt
			nc++
		}
		printf "compared %d\n", nc }' "$A" id.tsv > cmp.txt
cat cmp.txt
[ "$(sed -n 's/^compared //p' cmp.txt)" -ge 23 ] || die "fewer than the file's 23 coordinate actuators compared"
! grep -q '^FAIL' cmp.txt || die "invdyn differs from OpenSim RRA's actuator moments: $(grep '^FAIL' cmp.txt | head -3)"
pass "invdyn = OpenSim RRA's 23 coordinate actuators' moments on the Hamner model, RRA kinematics and running GRF (RMS <= 0.5 % of peak + 0.02 N m)"
