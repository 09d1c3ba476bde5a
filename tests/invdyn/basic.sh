# SPDX-License-Identifier: BSD-2-Clause
# basic.sh -- invdyn on the default model with synthetic motions whose
# residuals have closed forms: a body at rest weighs M g, a pelvis
# accelerated at a needs M a, ground forces of M g cancel the weight; the
# OpenSim 4 states form of the same motion gives the same output; -n, -S,
# -a, -B scale as they say; .sto output.
. "$TESTDIR/../lib.sh"
G=9.80665
# motion: 100 Hz, 1 s; every free coordinate of the default model + the free pelvis
# $1: pelvis_tx acceleration [m/s^2]; $2: knee amplitude [deg]
gen() {
	awk -v a="$1" -v A="$2" 'BEGIN {
		n = split("hip_flexion hip_adduction hip_rotation knee_angle ankle_angle subtalar_angle mtp_angle", c, " ")
		printf "# time[s]\tpelvis_tilt[deg]\tpelvis_list[deg]\tpelvis_rotation[deg]\tpelvis_tx[m]\tpelvis_ty[m]\tpelvis_tz[m]"
		for (s = 0; s < 2; s++) for (i = 1; i <= n; i++) printf "\t%s_%s[deg]", c[i], s ? "l" : "r"
		printf "\n"
		for (k = 0; k <= 100; k++) {
			t = k / 100
			printf "%.10g\t0\t0\t0\t%.12g\t0.95\t0", t, 0.5 * a * t * t
			for (s = 0; s < 2; s++) for (i = 1; i <= n; i++) printf "\t%.12g", c[i] == "knee_angle" ? 30 + A * sin(2 * 3.141592653589793 * t) : 0
			printf "\n"
		}
	}'
}
gen 0 0 > rest.tsv
invdyn -v -f -1 rest.tsv > rest.out 2> rest.err || die "invdyn at rest: $(cat rest.err)"
M=$(sed -n "s/.*model 'default' \([0-9.]*\) kg.*/\1/p" rest.err)
[ -n "$M" ] || die "no model mass in -v output"
pass "model mass from -v: $M kg"
near "$(col rest.out pelvis_ty_force | sed -n 50p)" "$(awk -v m=$M -v g=$G 'BEGIN { printf "%.10g", m * g }')" 1e-6 "at rest, no loads: pelvis_ty_force = M g"
near "$(col rest.out pelvis_tx_force | sed -n 50p)" 0 1e-9 "at rest: pelvis_tx_force = 0"
near "$(col rest.out pelvis_tz_force | sed -n 50p)" 0 1e-9 "at rest: pelvis_tz_force = 0"
near "$(col rest.out knee_angle_r_power | sed -n 50p)" 0 1e-12 "at rest: no joint power"
grep -q "residual pelvis_ty_force: RMS" rest.err || die "no residual summary on stderr"
pass "residual RMS and peak on stderr"
# accelerated pelvis: M a (the spline reproduces a quadratic exactly)
gen 2 0 > acc.tsv
invdyn -q -f -1 acc.tsv > acc.out || die "invdyn acc"
near "$(col acc.out pelvis_tx_force | sed -n 30p)" "$(awk -v m=$M 'BEGIN { printf "%.10g", 2 * m }')" 1e-6 "pelvis accelerated at 2 m/s^2: pelvis_tx_force = 2 M"
# the same motion as an OpenSim 4 states file (radians, state paths, speeds)
awk -F'\t' 'NR == 1 { n = NF; printf "acc\nversion=1\nnRows=101\nnColumns=%d\ninDegrees=no\nendheader\ntime", n
		for (i = 2; i <= NF; i++) { h = $i; sub(/\[.*$/, "", h); j = h; sub(/_[rl]$/, "", j)
			jn = (h ~ /^pelvis/) ? "ground_pelvis" : (j ~ /^knee/) ? "walker_knee_" substr(h, length(h)) : ""
			if (jn == "") { split(j, p, "_"); jn = p[1] "_" substr(h, length(h)) }
			if (j ~ /subtalar/) jn = "subtalar_" substr(h, length(h))
			u[i] = ($i ~ /\[deg\]/) ? 3.141592653589793 / 180 : 1
			printf "\t/jointset/%s/%s/value", jn, h }
		printf "\n"; next }
	{ printf "%s", $1; for (i = 2; i <= n; i++) printf "\t%.15g", $i * u[i]; printf "\n" }' acc.tsv > acc.sto
invdyn -q -f -1 acc.sto > acc4.out 2> acc4.err || die "OpenSim 4 states file: $(cat acc4.err)"
near "$(col acc4.out pelvis_tx_force | sed -n 30p)" "$(col acc.out pelvis_tx_force | sed -n 30p)" 1e-6 "OpenSim 4 states file (/jointset/... paths, radians) = the TSV in degrees"
# ground forces of M g (half under each foot) cancel the weight
awk -v m=$M -v g=$G 'BEGIN { print "# time[s]\tground_force_vx[N]\tground_force_vy[N]\tground_force_vz[N]\tground_force_px[m]\tground_force_py[m]\tground_force_pz[m]\tl_ground_force_vx[N]\tl_ground_force_vy[N]\tl_ground_force_vz[N]\tl_ground_force_px[m]\tl_ground_force_py[m]\tl_ground_force_pz[m]"
	for (k = 0; k <= 200; k++) printf "%.10g\t0\t%.10g\t0\t0.05\t0\t0.1\t0\t%.10g\t0\t0.05\t0\t-0.1\n", k / 200, m * g / 2, m * g / 2 }' > grf.tsv
invdyn -f -1 -y grf.tsv rest.tsv > grf.out 2> grf.err || die "-g: $(cat grf.err)"
near "$(col grf.out pelvis_ty_force | sed -n 50p)" 0 1e-6 "M g from the ground (r_ and l_ feet): pelvis_ty_force = 0"
# an ExternalLoads document naming the same table
cat > loads.xml <<'XML'
<?xml version="1.0" encoding="UTF-8"?>
<OpenSimDocument Version="40000">
	<ExternalLoads name="feet">
		<objects>
			<ExternalForce name="right">
				<applied_to_body>calcn_r</applied_to_body>
				<force_expressed_in_body>ground</force_expressed_in_body>
				<point_expressed_in_body>ground</point_expressed_in_body>
				<force_identifier>ground_force_v</force_identifier>
				<point_identifier>ground_force_p</point_identifier>
			</ExternalForce>
			<ExternalForce name="left">
				<applied_to_body>calcn_l</applied_to_body>
				<force_identifier>l_ground_force_v</force_identifier>
				<point_identifier>l_ground_force_p</point_identifier>
			</ExternalForce>
		</objects>
		<datafile>grf.tsv</datafile>
	</ExternalLoads>
</OpenSimDocument>
XML
invdyn -q -f -1 -x loads.xml rest.tsv > xml.out || die "-x"
near "$(col xml.out hip_flexion_r_moment | sed -n 50p)" "$(col grf.out hip_flexion_r_moment | sed -n 50p)" 1e-9 "-x ExternalLoads = -g plain table (hip moment)"
# -n, -S, -a, -B
gen 0 20 > knee.tsv
invdyn -q knee.tsv > k.out && invdyn -q -n knee.tsv > kn.out || die "knee motion"
near "$(col kn.out knee_angle_r_moment | sed -n 40p)" "$(awk -v a="$(col k.out knee_angle_r_moment | sed -n 40p)" -v m=$M 'BEGIN { printf "%.10g", a / m }')" 1e-9 "-n: per kg"
invdyn -q -S -t 0:1 knee.tsv > s1.tsv && invdyn -q -S -a 0.3 -t 0:1 knee.tsv > s3.tsv && invdyn -q -S -a 0.3 -B 80 -t 0:1 -O op.tsv knee.tsv > s80.tsv || die "-S"
row() { awk -F'\t' -v c="$2" -v k="$3" '/^#/ { next } $1 == c { print $k }' "$1"; }
near "$(row s1.tsv knee_angle_r 6)" "$(awk 'BEGIN { printf "%.6f", 20 * 2 * 3.141592653589793 }')" 0.05 "-S: peak knee speed = 20 deg x 2 pi rad/s"
near "$(row s3.tsv knee_angle_r 2)" "$(awk -v a="$(row s1.tsv knee_angle_r 2)" 'BEGIN { printf "%.10g", 0.3 * a }')" 1e-6 "-a 0.3: 30 % of the peak torque"
near "$(row s3.tsv knee_angle_r 7)" "$(awk -v a="$(row s1.tsv knee_angle_r 7)" 'BEGIN { printf "%.10g", 0.3 * a }')" 1e-6 "-a 0.3: 30 % of the positive work"
near "$(row s80.tsv knee_angle_r 2)" "$(awk -v a="$(row s3.tsv knee_angle_r 2)" -v m=$M 'BEGIN { printf "%.10g", a * 80 / m }')" 1e-6 "-B 80: scaled to 80 kg"
near "$(col op.tsv knee_angle_r.speed | sed -n 1p)" "$(awk 'BEGIN { printf "%.6f", 20 * 2 * 3.141592653589793 }')" 0.05 "-O: operating points, knee speed at t = 0"
grep -q "^knee_angle_r	" s1.tsv && ! grep -q "^pelvis_tx	" s1.tsv && ! grep -q "^lumbar" s1.tsv || die "-S rows"
pass "-S: joint rows only (no pelvis, no locked lumbar)"
# .sto output
invdyn -q -f -1 -o r.sto rest.tsv && grep -q "^endheader" r.sto && grep -q "pelvis_ty_force" r.sto || die ".sto output"
pass ".sto output"
