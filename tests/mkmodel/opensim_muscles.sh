# SPDX-License-Identifier: BSD-2-Clause
# OpenSim 4.6 (build/venv-opensim, mk/opensim.sh; skipped without it)
# evaluates the muscles mkmodel -x writes with their own classes: the tendon
# force in static fibre-tendon equilibrium (osim_force.py: OpenSim's
# equilibrateMuscles, fibre velocity 0) against msk's (isometric's moment of
# each muscle over momentarm's moment arm, the same pose), at full
# activation (active force-length + passive + tendon) and at 0.01 (the
# classes' activation floor: passive + tendon), knee 0-90 deg:
# 1. a generated model (the default model with curves records):
#    DeGrooteFregly2016Muscle to 3e-4 f0 (bflh_r 1.3e-4 and semiten_r 2.5e-4
#    at knee 0, where the moment arm changes fastest: msk's force is taken as
#    isometric's moment over momentarm's arm, the paths' lengths agree to
#    1e-7 m);
#    Thelen2003Muscle (OpenSim's
#    default constants) and msk's own law written as Thelen2003Muscle within
#    the 0.002 f0 of msk's C1 blends of Thelen's passive and tendon curves
#    (lib/muscle.c; the report line: passive 0.0009 + tendon 0.0008 f0);
# 2. Arnold 2010 (../shared): Schutte1993Muscle_Deprecated with the file's
#    splines, knee 30-90 deg, to OpenSim's own equilibrium tolerance 0.01 f0
#    (Schutte1993Muscle_Deprecated::computeIsometricForce, ERROR_LIMIT);
# 3. Rajagopal 2016 (../shared): OpenSim on msk's export of the Millard2012
#    muscles gives OpenSim's forces on the original file (elastic tendons) to
#    1e-6 f0: the curves are carried exactly.  msk's own Millard evaluation
#    (lib/muscle.c) against OpenSim's is printed, not asserted: it differs
#    by several per cent of the force (see the report of issue 12).
. "$TESTDIR/../lib.sh"
[ "${MSK_SAN:-0}" = 1 ] && skip "OpenSim runs in Python: tested in the plain build's pass"
opensim_python
src="$MSK_SHAREDIR/models/default.msk"
[ -f "$src" ] || skip "no compiled default model"

# compare MODEL OSIM COORD RANGE MUSCLES POSE -> lines "muscle act deg msk_N opensim_N f0"
compare() {
	momentarm -m "$1" -j "$3" -r "$4" -M "$5" -p "$6" 2>/dev/null | grep -v '^#' > ma.dat || die "momentarm $1"
	for a in 1 0.01; do
		isometric -m "$1" -j "$3" -r "$4" -M "$5" -p "$6" -a $a 2>/dev/null | grep -v '^#' |
			awk -v a=$a '{ printf "%s\t%s", a, $1; for (i = 5; i <= NF; i++) printf "\t%s", $i; print "" }'
	done > iso.dat
	[ -s iso.dat ] || die "isometric $1"
	"$PY" "$TESTDIR/osim_force.py" "$2" "$3" "$4" "$5" 1,0.01 "$6" 2> err.txt | grep -v '^#' > os.dat || die "OpenSim on $2: $(tail -3 err.txt)"
	mkmodel -q -o f0.msk "$1" 2>/dev/null || cp "$1" f0.msk
	awk -F'\t' -v M="$5" 'BEGIN { n = split(M, mu, ",") }
		FNR == 1 { f++ } f == 1 { r[$1] = $0; next } f == 2 { iso[$1 SUBSEP $2] = $0; next }
		f == 3 { split($0, w, " "); if (w[1] == "muscle") F0[w[2]] = w[6]; next }
		{ split(iso[$1 SUBSEP $2], I, "\t"); split(r[$2], R, "\t")
		  for (i = 3; i <= NF; i++) { arm = R[i - 1] / 100; printf "%s %s %s %.10g %s %s\n", mu[i - 2], $1, $2, (arm == 0 ? 0 : I[i] / arm), $i, F0[mu[i - 2]] } }' \
		ma.dat iso.dat f0.msk os.dat
}
# worst |msk - OpenSim| / f0 over the lines of muscles matching $1 (awk regexp): "worst muscle act deg"
worst() { awk -v re="$1" '$1 ~ re { d = $4 - $5; if (d < 0) d = -d; d /= $6; n++; if (d >= w) { w = d; l = $1 " a=" $2 " " $3 "deg" } } END { printf "%.3g %d %s\n", w, n, l }'; }

# 1: with OpenSim's wrapping rule (model.tsv wrap_segments first), so that the paths have OpenSim's lengths
cp -r "$MSK_SHAREDIR/models/default" first
sed 's/^wrap_segments	all/wrap_segments	first/' "$MSK_SHAREDIR/models/default/model.tsv" > first/model.tsv
grep -q '^wrap_segments	first' first/model.tsv || die "model.tsv has no wrap_segments line"
mkmodel -q -o first.msk ./first || die "first: build"
src=first.msk
end=$(grep -n '^end$' "$src" | cut -d: -f1)
awk -v l="$end" 'NR == l { print "curves vasint_r thelen 6 0.45 5 0.6 0.04 0.25 1.4"; print "curves bflh_r degroote 3 0.6 0.049 1.2"
	print "curves semiten_r degroote 3 0.5 0.04 1" } { print }' "$src" > x.msk
mkmodel -q -x x.osim ./x.msk || die "export"
compare ./x.msk x.osim knee_angle_r 0:90:30 vasint_r,bflh_r,semiten_r,vaslat_r,recfem_r,bfsh_r ankle_angle_r=10 > all.txt
[ "$(wc -l < all.txt)" -eq 48 ] || die "$(wc -l < all.txt) states compared, want 48: $(head -3 all.txt)"
set -- $(worst '^vasint_r$' < all.txt); near "$1" 0 0.002 "Thelen2003Muscle (vasint_r, OpenSim's constants), $2 states: OpenSim's tendon force = msk's within msk's C1 blends of the Thelen curves (worst $3 $4 $5) [f0]"
set -- $(worst '^bflh_r$' < all.txt); near "$1" 0 3e-4 "DeGrooteFregly2016Muscle (bflh_r), $2 states: OpenSim's = msk's (worst $3 $4 $5) [f0]"
set -- $(worst '^semiten_r$' < all.txt); near "$1" 0 3e-4 "DeGrooteFregly2016Muscle (semiten_r, other curve parameters), $2 states: OpenSim's = msk's (worst $3 $4 $5) [f0]"
set -- $(worst '^(vaslat_r|recfem_r|bfsh_r)$' < all.txt); near "$1" 0 0.002 "msk's own law as Thelen2003Muscle (vaslat_r, recfem_r, bfsh_r), $2 states: within the reported curve differences (worst $3 $4 $5) [f0]"

osim="$SHARED/reference/opensim/Arnold2010_pelvisFixed.osim"
if [ -f "$osim" ]; then
	# 2
	mkmodel -q -i "$osim" -o arn.msk && mkmodel -q -i "$osim" -x arn.osim || die "Arnold: import, export"
	compare ./arn.msk arn.osim knee_angle_r 30:90:15 gasmed_r,bflh_r,bfsh_r,vasint_r,recfem_r,semimem_r,semiten_r,grac_r hip_flexion_r=0,ankle_angle_r=0 > all.txt
	[ "$(wc -l < all.txt)" -eq 80 ] || die "Arnold: $(wc -l < all.txt) states"
	set -- $(worst . < all.txt); near "$1" 0 0.01 "Arnold 2010, Schutte1993Muscle_Deprecated (8 knee muscles), $2 states: OpenSim's tendon force on the export = msk's (worst $3 $4 $5) [f0]"
	# 3
	raj="$SHARED/reference/opensim/Rajagopal2016.osim"
	mkmodel -q -i "$raj" -o raj.msk && mkmodel -q -i "$raj" -x raj.osim || die "Rajagopal: import, export"
	sed 's/<ignore_tendon_compliance>true</<ignore_tendon_compliance>false</' "$raj" > rajel.osim
	M=recfem_r,bflh_r,vasint_r,gasmed_r,semimem_r P=hip_flexion_r=0,ankle_angle_r=0
	compare ./raj.msk raj.osim knee_angle_r 0:90:30 $M $P > all.txt
	cp os.dat a.dat
	"$PY" "$TESTDIR/osim_force.py" rajel.osim knee_angle_r 0:90:30 $M 1,0.01 $P 2> err.txt | grep -v '^#' > b.dat || die "OpenSim on the original: $(tail -3 err.txt)"
	[ "$(wc -l < a.dat)" -eq 8 ] || die "Rajagopal: rows"
	w=$(paste a.dat b.dat | awk '{ for (i = 3; i <= 7; i++) { d = ($i - $(i + 7)) / ($(i + 7) > 1 ? $(i + 7) : 1); if (d < 0) d = -d; if (d > w) w = d } } END { printf "%.3g", w }')
	near "$w" 0 1e-6 "Rajagopal 2016, Millard2012EquilibriumMuscle: OpenSim on msk's export = OpenSim on the original, 40 states (relative)"
	echo "## known: msk's Millard evaluation vs OpenSim's, $(worst . < all.txt | awk '{ print $2 " states, worst " $1 " f0 (" $3 " " $4 " " $5 ")" }')"
else
	echo "skipped: Arnold 2010 and Rajagopal 2016 parts (no ../shared/reference)"
fi
exit 0
