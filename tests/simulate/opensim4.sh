# SPDX-License-Identifier: BSD-2-Clause
# OpenSim 4 states files (Moco, the 4.x tools): state-path columns
# (/jointset/<joint>/<coord>/value and .../speed, /forceset/<muscle>/activation
# and .../fiber_length), radians, an .sto header with inDegrees=no.  gaitfit
# -r, invdyn and simulate -I read them to the same numbers as msk's own
# plain-column table in degrees, through the one reader (lib/motion.c); bad
# state paths, speeds without values and mixed degrees are refused at
# file:line:col.
. "$TESTDIR/../lib.sh"
coords="$MSK_SHAREDIR/models/default/coords.tsv"
# a run of the Fig. 15 experiment, every column simulate writes
fesgen -g hip-flexion -t 0.4 > exc.tsv || die "fesgen"
simulate -d 0.01 exc.tsv > run.tsv || die "simulate"
# to_sto IN FIRST_TIME: msk's table in degrees -> an OpenSim 4 states file from
# FIRST_TIME on: coordinate values/speeds in rad, rad/s under their model
# joint's path, activations, fibre lengths in m; other columns dropped
to_sto() {
	awk -F'\t' -v OFS='\t' -v t0="$2" -v pi=3.141592653589793 '
		FNR == NR { if ($0 !~ /^#/) { joint[$1] = $2; if ($1 ~ /_r$/ && $2 ~ /_r$/) {
			l = $1; sub(/_r$/, "_l", l); jl = $2; sub(/_r$/, "_l", jl); joint[l] = jl } }; next }
		/^##/ { next }
		/^#/ { sub(/^# ?/, ""); n = 0
			for (i = 1; i <= NF; i++) {
				h = $i; u = ""; if (match(h, /\[.*\]$/)) { u = substr(h, RSTART + 1, RLENGTH - 2); h = substr(h, 1, RSTART - 1) }
				b = h; w = "value"; if (sub(/\.speed$/, "", b)) w = "speed"
				if (i == 1) p = "time"
				else if (b in joint && (w == "speed" || b == h)) p = "/jointset/" joint[b] "/" b "/" w
				else if (sub(/\.activation$/, "", b)) p = "/forceset/" b "/activation"
				else if (sub(/\.fibre_length$/, "", b)) p = "/forceset/" b "/fiber_length"
				else continue
				k[++n] = i; lab[n] = p
				f[n] = (u == "deg" || u == "deg/s") ? pi / 180 : (u == "cm") ? 0.01 : 1
			}
			next }
		$1 + 0 >= t0 - 1e-9 { rows[++nr] = $0 }
		END {
			print "states"; print "version=1"; print "nRows=" nr; print "nColumns=" n; print "inDegrees=no"; print "endheader"
			s = lab[1]; for (j = 2; j <= n; j++) s = s OFS lab[j]; print s
			for (r = 1; r <= nr; r++) { split(rows[r], v, "\t"); s = v[k[1]]
				for (j = 2; j <= n; j++) s = s OFS sprintf("%.17g", v[k[j]] * f[j]); print s }
		}' "$coords" "$1"
}
to_sto run.tsv 0 > run.sto
grep -q '^/\|	/jointset/hip_r/hip_flexion_r/value	/jointset/hip_r/hip_flexion_r/speed' run.sto || die "converter: no state paths: $(sed -n 7p run.sto | cut -c1-200)"
grep -q '/forceset/psoas_r/activation' run.sto && grep -q '/forceset/psoas_r/fiber_length' run.sto || die "converter: no muscle states"

# gaitfit -f: the states file as reference is the same curve as the table
# (row by row: RMSE 0), and against another run it gives the report the plain
# reference gives
gaitfit -f run.sto run.tsv > self.tsv 2> self.err || die "gaitfit -f states file: $(cat self.err)"
for j in hip_flexion_r knee_angle_r ankle_angle_r; do
	near "$(awk -v j=$j '$1 == j { print $2 }' self.tsv)" 0 1e-9 "gaitfit -f run.sto run.tsv: $j RMSE"
done
fesgen -g hip-flexion -t 0.4 -A 0.6 > exc2.tsv || die "fesgen 2"
simulate -d 0.01 exc2.tsv > run2.tsv || die "simulate 2"
gaitfit -f run.tsv run2.tsv > p.tsv || die "gaitfit plain"
gaitfit -f run.sto run2.tsv > s.tsv || die "gaitfit states"
for j in hip_flexion_r knee_angle_r ankle_angle_r; do
	want=$(awk -v j=$j '$1 == j { print $2 }' p.tsv)
	awk -v w="$want" 'BEGIN { exit !(w > 0.01) }' || die "the second run should differ from the first ($j RMSE $want)"
	near "$(awk -v j=$j '$1 == j { print $2 }' s.tsv)" "$want" 1e-9 "gaitfit: $j RMSE, states reference = plain reference"
done

# invdyn (pelvis kept welded): the same joint moments from either file
invdyn -q -W run.tsv > id_p.tsv 2> id_p.err || die "invdyn plain: $(cat id_p.err)"
invdyn -q -W run.sto > id_s.tsv 2> id_s.err || die "invdyn states: $(cat id_s.err)"
[ "$(wc -l < id_p.tsv)" -eq "$(wc -l < id_s.tsv)" ] || die "invdyn: row counts differ"
for c in hip_flexion_r_moment knee_angle_r_moment ankle_angle_r_moment; do
	d=$(paste "$(col id_p.tsv $c > a.col; echo a.col)" "$(col id_s.tsv $c > b.col; echo b.col)" |
		awk 'BEGIN { m = 0; n = 0 } { d = $1 - $2; if (d < 0) d = -d; if (d > m) m = d; n++ } END { print (n > 10) ? m : "none" }')
	near "$d" 0 1e-7 "invdyn: $c from the states file = from the table (max |difference| over the run, N m)"
done

# simulate -I: the state at 0.2 s of the run, from the plain table and from
# the states file, starts the same run, and that state is the run's own
awk -F'\t' '/^#/ || $1 + 0 >= 0.2 - 1e-9' run.tsv > at.tsv
to_sto run.tsv 0.2 > at.sto
simulate -d 0.01 -t 0.1 -I at.tsv exc.tsv > i_p.tsv 2> i_p.err || die "simulate -I table: $(cat i_p.err)"
simulate -d 0.01 -t 0.1 -I at.sto exc.tsv > i_s.tsv 2> i_s.err || die "simulate -I states: $(cat i_s.err)"
for c in hip_flexion_r hip_flexion_r.speed knee_angle_r knee_angle_r.speed ankle_angle_r psoas_r.activation psoas_r.fibre_length iliacus_r.activation; do
	w=$(col run.tsv $c | sed -n 21p)
	near "$(col i_p.tsv $c | sed -n 1p)" "$w" 1e-8 "simulate -I at.tsv: initial $c = the run's at 0.2 s"
	near "$(col i_s.tsv $c | sed -n 1p)" "$w" 1e-8 "simulate -I at.sto: initial $c = the run's at 0.2 s"
done
awk -v x="$(col run.tsv hip_flexion_r | sed -n 21p)" 'BEGIN { exit !(x > 5) }' || die "the state at 0.2 s should be away from rest"
for c in hip_flexion_r knee_angle_r psoas_r.fibre_length; do
	near "$(col i_s.tsv $c | tail -1)" "$(col i_p.tsv $c | tail -1)" 1e-7 "simulate -I: $c after 0.1 s, states file = table"
done

# bad input: file:line:col, exit 1, for every reader
hdr=$(sed -n 7p run.sto)
mk() { { sed -n 1,6p run.sto; printf '%s\n' "$1"; sed -n '8,$p' run.sto; } > "$2"; }
mk "$(printf '%s' "$hdr" | sed 's|/jointset/hip_r/hip_flexion_r/value|/jointset/hip_r/hip_flexon_r/value|')" unk.sto
mk "$(printf '%s' "$hdr" | sed 's|/jointset/hip_r/hip_flexion_r/value|/jointset/ankle_r/hip_flexion_r/value|')" wj.sto
mk "$(printf '%s' "$hdr" | sed 's|/jointset/hip_r/hip_flexion_r/value|/jointset/hip_r/hip_flexion_r/valeu|')" bw.sto
mk "$(printf '%s' "$hdr" | sed 's|/jointset/hip_r/hip_flexion_r/value|hip_flexion_r[deg]|')" mix.sto
cu=$(awk -F'\t' -v n=/jointset/hip_r/hip_flexon_r/value '{ for (i = 1; i <= NF; i++) if ($i == n) print i }' unk.sto)
# a speed without its value: the value column dropped
awk -F'\t' -v OFS='\t' 'NR < 7 { print; next } NR == 7 { for (i = 1; i <= NF; i++) if ($i == "/jointset/hip_r/hip_flexion_r/value") c = i }
	{ s = ""; for (i = 1; i <= NF; i++) if (i != c) s = s (s == "" ? "" : OFS) $i; print s }' run.sto > nov.sto
cs=$(awk -F'\t' 'NR == 7 { for (i = 1; i <= NF; i++) if ($i == "/jointset/hip_r/hip_flexion_r/speed") print i }' nov.sto)
for tool in "gaitfit -f" "invdyn -q -W" "simulate -t 0.01 exc.tsv -I"; do
	g=""; [ "$tool" = "gaitfit -f" ] && g=run.tsv
	if [ -n "$g" ]; then
		# without a model gaitfit cannot know the misspelt name: it misses hip_flexion_r
		expect_fail 1 "unk.sto:7:$((cu + 1)): .*speed of 'hip_flexion_r' without its value column" $tool unk.sto $g
	else
		expect_fail 1 "unk.sto:7:$cu: .*no coordinate 'hip_flexon_r'" $tool unk.sto $g
	fi
	expect_fail 1 "mix.sto:7:$cu: .*contradicts the header's inDegrees=no" $tool mix.sto $g
	expect_fail 1 "nov.sto:7:$cs: .*speed of 'hip_flexion_r' without its value" $tool nov.sto $g
	expect_fail 1 "bw.sto:7:$cu: .*\.\.\./value or \.\.\./speed" $tool bw.sto $g
done
# a wrong joint needs the model (gaitfit reads curves without one)
expect_fail 1 "wj.sto:7:$cu: .*'hip_flexion_r' is on joint 'hip_r'.*not on 'ankle_r'" invdyn -q -W wj.sto
expect_fail 1 "wj.sto:7:$cu: .*'hip_flexion_r' is on joint 'hip_r'.*not on 'ankle_r'" simulate -t 0.01 -I wj.sto exc.tsv
# a joint the model lacks (gait2392's knee_r for walker_knee_r): mapped by the
# coordinate, said on stderr
mk "$(printf '%s' "$hdr" | sed 's|/jointset/walker_knee_r/knee_angle_r/value|/jointset/knee_r/knee_angle_r/value|')" kr.sto
grep -q /jointset/knee_r/ kr.sto || die "kr.sto: no knee_r path"
invdyn -W kr.sto > id_k.tsv 2> id_k.err || die "invdyn knee_r: $(cat id_k.err)"
grep -q "a joint model 'default' lacks, mapped by the coordinate's name: '/jointset/knee_r/knee_angle_r/value'" id_k.err || die "no note of the knee_r joint: $(cat id_k.err)"
[ "$(grep -v "^##" id_k.tsv | md5sum)" = "$(grep -v "^##" id_s.tsv | md5sum)" ] || die "knee_r path: other moments"
pass "a joint the model lacks: mapped by the coordinate's name, with a note"
