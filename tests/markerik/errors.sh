# SPDX-License-Identifier: BSD-2-Clause
# markerik on bad input: clear messages with file:line, exit 1 where the
# result would be wrong, 2 for bad usage; no half-written output.
. "$TESTDIR/../lib.sh"
awk 'BEGIN { OFS = "\t"; print "# time[s]\thip_flexion_r[deg]\tknee_angle_r[deg]";
	for (i = 0; i < 10; i++) print i / 100, 20 * sin(i / 3), 30 + 20 * sin(i / 4) }' > motion.tsv
markerik -G motion.tsv -o walk.trc 2>/dev/null || die "-G"
# unknown units
sed '3s/\tmm\t/\tinch\t/' walk.trc > inch.trc
expect_fail 1 "inch.trc:3:5: Units 'inch': unknown (mm, cm or m)" markerik -o out.mot inch.trc
[ ! -e out.mot ] || die "output left behind"
# a bad number, a time that goes back
awk -F'\t' -v OFS='\t' 'NR == 9 { $5 = "1.2.3" } { print }' walk.trc > bad.trc
expect_fail 1 "bad.trc:9:5: marker .* bad number '1.2.3'" markerik bad.trc
awk -F'\t' -v OFS='\t' 'NR == 10 { $2 = "0" } { print }' walk.trc > back.trc
expect_fail 1 "back.trc:10:2: time 0 does not increase" markerik back.trc
# NaN fields are gaps: the frame is solved from the other markers
awk -F'\t' -v OFS='\t' 'NR == 9 { $3 = "NaN"; $4 = "NaN"; $5 = "NaN" } { print }' walk.trc > gap.trc
markerik -q gap.trc > gap.tsv 2>err.txt || die "a gap: $(cat err.txt)"
pass "NaN marker fields: a gap, the frame still solved"
# fewer than three markers on a body in a frame: flagged, solved from the rest
awk -F'\t' -v OFS='\t' 'NR == 4 { for (i = 3; i <= NF; i++) if ($i ~ /^R\.(Thigh|Knee)/) k[i] = 1 } NR == 10 { for (i in k) { $i = ""; $(i+1) = ""; $(i+2) = "" } } { print }' walk.trc > sparse.trc
markerik sparse.trc > sp.tsv 2>err.txt || die "sparse: $(cat err.txt)"
grep -q "sparse.trc:10: frame 4 (t = 0.03 s): 1 body(ies) with fewer than 3 markers (femur_r: 0): solved from the rest" err.txt || die "no sparse flag: $(cat err.txt)"
pass "a frame with no thigh markers: flagged with file:line, solved"
near "$(col sp.tsv knee_angle_r | sed -n 4p)" "$(col motion.tsv knee_angle_r | sed -n 4p)" 1e-6 "... and its knee angle still right"
# a time range outside the file
expect_fail 1 "walk.trc: time range 5..6 s holds no frame (the file runs 0..0.09 s)" markerik -t 5:6 -o out.mot walk.trc
[ ! -e out.mot ] || die "output left behind"
# a set-up's task on a marker the model lacks: listed; refused unless -a
cat > setup.xml <<'X'
<?xml version="1.0" encoding="UTF-8"?>
<OpenSimDocument Version="30000">
<InverseKinematicsTool name="t">
<marker_file>walk.trc</marker_file>
<time_range>0 0.05</time_range>
<output_motion_file>setup_out.mot</output_motion_file>
<IKTaskSet name="t"><objects>
<IKMarkerTask name="R.Heel"><apply>true</apply><weight>1</weight></IKMarkerTask>
<IKMarkerTask name="R.Nose"><apply>true</apply><weight>1</weight></IKMarkerTask>
</objects></IKTaskSet>
</InverseKinematicsTool>
</OpenSimDocument>
X
for k in R.ASIS L.ASIS V.Sacral R.Thigh.Upper R.Thigh.Front R.Thigh.Rear R.Knee.Lat R.Knee.Med R.Shank.Upper R.Shank.Front R.Shank.Rear R.Ankle.Lat R.Ankle.Med R.Toe.Tip L.Thigh.Upper L.Thigh.Front L.Knee.Lat L.Knee.Med L.Shank.Upper L.Shank.Front L.Ankle.Lat L.Ankle.Med L.Heel L.Toe.Tip; do
	sed -i "s|<IKMarkerTask name=\"R.Heel\">|<IKMarkerTask name=\"$k\"><apply>true</apply><weight>1</weight></IKMarkerTask>\n&|" setup.xml
done
line=$(grep -n 'R.Nose' setup.xml | cut -d: -f1)
expect_fail 1 "setup.xml:$line: marker task 'R.Nose': the model has no such marker" markerik -s ./setup.xml
[ ! -e setup_out.mot ] || die "output left behind"
markerik -a -s ./setup.xml 2>err.txt || die "-a: $(cat err.txt)"
grep -q "warning: ./setup.xml:$line: marker task 'R.Nose'" err.txt || die "-a: R.Nose not listed: $(cat err.txt)"
[ "$(sed -n 's/^nRows=//p' setup_out.mot)" -eq 6 ] || die "set-up's time range and output file: $(head -5 setup_out.mot)"
pass "-a: the unknown task listed and ignored; the set-up's time range and output file used"
# a broken set-up
printf '<InverseKinematicsTool>\n<time_range>0 x</time_range>\n</InverseKinematicsTool>\n' > broken.xml
expect_fail 1 "broken.xml:2: <time_range>: bad number" markerik -s broken.xml walk.trc
printf '<InverseKinematicsTool>\n<time_range>0 1\n' > trunc.xml
expect_fail 1 "trunc.xml:[0-9]*: not XML" markerik -s trunc.xml walk.trc
# a missing file, bad usage, a full disk
expect_fail 1 "nofile.trc: cannot open" markerik nofile.trc
expect_fail 2 "usage: markerik" markerik -n -3 walk.trc
expect_fail 2 "time range must be T0:T1" markerik -t 3:1 walk.trc
expect_fail 2 "usage: markerik" markerik -Z walk.trc
if [ -w /dev/full ]; then expect_fail 1 "write error" markerik -o /dev/full walk.trc; fi
markerik -h > help.txt || die "-h"
grep -q "^usage: markerik" help.txt || die "-h text"; pass "-h prints usage to stdout, exit 0"
