# SPDX-License-Identifier: BSD-2-Clause
# scalemodel on the default model: a subject made by manual factors, its
# static trial generated (markerik -G), then a ScaleTool set-up measures the
# factors back; masses to the subject's mass both ways; marker placement.
. "$TESTDIR/../lib.sh"
scalemodel -q -n -S pelvis=1.05,femur_r=1.12,femur_l=1.12,tibia_r=0.93,tibia_l=0.93,calcn_r=1.08,calcn_l=1.08 -o subject.msk 2>err.txt \
	|| die "manual scaling: $(cat err.txt)"
pass "manual factors (-S) on the default model"
printf '# time[s]\thip_flexion_r[deg]\tknee_angle_r[deg]\thip_flexion_l[deg]\n0\t10\t20\t5\n0.01\t10\t20\t5\n0.02\t10\t20\t5\n' > pose.tsv
markerik -m ./subject.msk -G pose.tsv -o static.trc 2>err.txt || die "-G: $(cat err.txt)"
cat > scale.xml <<'X'
<?xml version="1.0" encoding="UTF-8"?>
<OpenSimDocument Version="30000">
<ScaleTool name="s">
<mass>72.5</mass>
<ModelScaler>
<apply>true</apply>
<scaling_order> measurements </scaling_order>
<marker_file>static.trc</marker_file>
<time_range>0 0.02</time_range>
<preserve_mass_distribution>true</preserve_mass_distribution>
<MeasurementSet><objects>
<Measurement name="pelvis"><apply>true</apply>
<MarkerPairSet><objects><MarkerPair><markers> R.ASIS L.ASIS </markers></MarkerPair></objects></MarkerPairSet>
<BodyScaleSet><objects><BodyScale name="pelvis"><axes> X Y Z </axes></BodyScale></objects></BodyScaleSet></Measurement>
<Measurement name="thigh"><apply>true</apply>
<MarkerPairSet><objects><MarkerPair><markers> R.Thigh.Upper R.Knee.Lat </markers></MarkerPair><MarkerPair><markers> L.Thigh.Upper L.Knee.Lat </markers></MarkerPair></objects></MarkerPairSet>
<BodyScaleSet><objects><BodyScale name="femur_r"><axes> X Y Z </axes></BodyScale><BodyScale name="femur_l"><axes> X Y Z </axes></BodyScale></objects></BodyScaleSet></Measurement>
<Measurement name="shank"><apply>true</apply>
<MarkerPairSet><objects><MarkerPair><markers> R.Shank.Upper R.Ankle.Lat </markers></MarkerPair></objects></MarkerPairSet>
<BodyScaleSet><objects><BodyScale name="tibia_r"><axes> X Y Z </axes></BodyScale><BodyScale name="tibia_l"><axes> X Y Z </axes></BodyScale></objects></BodyScaleSet></Measurement>
<Measurement name="foot"><apply>true</apply>
<MarkerPairSet><objects><MarkerPair><markers> R.Heel R.Toe.Tip </markers></MarkerPair></objects></MarkerPairSet>
<BodyScaleSet><objects><BodyScale name="calcn_r"><axes> X Y Z </axes></BodyScale><BodyScale name="calcn_l"><axes> X Y Z </axes></BodyScale></objects></BodyScaleSet></Measurement>
</objects></MeasurementSet>
</ModelScaler>
<MarkerPlacer><apply>true</apply><marker_file>static.trc</marker_file><time_range>0 0.02</time_range></MarkerPlacer>
</ScaleTool>
</OpenSimDocument>
X
scalemodel -s ./scale.xml -f fac.tsv -o back.msk 2>err.txt || die "scalemodel -s: $(cat err.txt)"
for b in pelvis:1.05 femur_r:1.12 femur_l:1.12 tibia_r:0.93 tibia_l:0.93 calcn_r:1.08 calcn_l:1.08; do
	near "$(awk -F'\t' -v b="${b%%:*}" '$1 == b { print $2 }' fac.tsv)" "${b#*:}" 1e-8 "${b%%:*} factor measured back"
done
near "$(awk -F'\t' '$1 == "talus_r" { print $2 }' fac.tsv)" 1 0 "a body no measurement names keeps factor 1"
near "$(awk -F'\t' '!/^#/ { s += $5 } END { printf "%.9f", s }' fac.tsv)" 72.5 1e-6 "masses sum to the set-up's 72.5 kg"
grep -q "static pose .* marker RMS 0.00 cm" err.txt || die "static pose not exact: $(cat err.txt)"
pass "marker placement: the static IK on the scaled model is exact"
# the measured model equals the manually scaled one (same factors, same placement)
near "$(awk '$1 == "joint" && $2 == "walker_knee_r" { v[++n] = $7 } END { printf "%.12f", v[1] - v[2] }' subject.msk back.msk)" 0 1e-9 \
	"the knee frame of the measured model is the manual model's"
# masses by volume: femur/pelvis mass ratio changes by (1.12/1.05)^3
scalemodel -q -n -U -B 70 -S pelvis=1.05,femur_r=1.12 -f vol.tsv -o /dev/null 2>err.txt || die "-d: $(cat err.txt)"
mkmodel -q -o def.msk "$MSK_SHAREDIR/models/default"
r=$(awk -F'\t' 'FILENAME == ARGV[1] && /^body / { split($0, w, " "); m0[w[2]] = w[3] } FILENAME == ARGV[2] && !/^#/ { m[$1] = $5 }
	END { printf "%.9f", (m["femur_r"] / m0["femur_r"]) / (m["pelvis"] / m0["pelvis"]) }' def.msk vol.tsv)
near "$r" "$(awk 'BEGIN { printf "%.9f", (1.12 / 1.05) ^ 3 }')" 1e-8 "-d: femur vs pelvis mass ratio by their volume change"
near "$(awk -F'\t' '!/^#/ { s += $5 } END { printf "%.9f", s }' vol.tsv)" 70 1e-6 "-d -M 70: total 70 kg"
# bad input
awk -F'\t' -v OFS='\t' 'NR == 4 { for (i = 3; i <= NF; i++) if ($i == "R.Heel") k = i } NR > 6 && k { $k = ""; $(k+1) = ""; $(k+2) = "" } { print }' static.trc > noheel.trc
expect_fail 1 "measurement 'foot': marker pair R.Heel - R.Toe.Tip is missing in every frame" scalemodel -s ./scale.xml -o o.msk noheel.trc
[ ! -e o.msk ] || die "output left behind"
sed 's|<time_range>0 0.02</time_range>|<time_range>3 4</time_range>|' scale.xml > late.xml
expect_fail 1 "time range 3..4 s holds no frame" scalemodel -s ./late.xml -o o.msk
sed 's|R.Heel R.Toe.Tip|R.Heel R.Nose|' scale.xml > nose.xml
expect_fail 1 "measurement 'foot': the model has no marker 'R.Nose'" scalemodel -s ./nose.xml -o o.msk
expect_fail 1 "no body 'femur_x'" scalemodel -n -S femur_x=1.1 -o o.msk
expect_fail 2 "factors must be positive" scalemodel -n -S femur_r=-1 -o o.msk
expect_fail 2 "mass must be a positive" scalemodel -n -B 0 -o o.msk
# the scaled model in OpenSim 4 format (-o FILE.osim: the exporter of mkmodel -x): imported
# back it is the .msk scalemodel writes, to the moment arms and every summary number
scalemodel -s ./scale.xml -o back.osim 2>err.txt || die "scalemodel -o back.osim: $(cat err.txt)"
head -2 back.osim | grep -q '<OpenSimDocument Version="40000"' || die "back.osim is not an OpenSim 4 document"
grep -q "not in OpenSim: " err.txt || die "the exporter's list is not on stderr: $(cat err.txt)"
mkmodel -q -i back.osim -o back2.msk || die "back.osim does not import"
mkmodel -s -n ./back.msk | grep -v '^## \(mkmodel\|source\)' > s1.txt
mkmodel -s -n ./back2.msk | grep -v '^## \(mkmodel\|source\)' > s2.txt
cmp -s s1.txt s2.txt || die "scaled .osim differs from scaled .msk: $(diff s1.txt s2.txt | head -4)"
for mdl in back back2; do momentarm -m ./$mdl.msk -j knee_angle_r -r 0:120:10 > $mdl.ma || die "momentarm $mdl"; done
grep -v '^##' back.ma > a.dat; grep -v '^##' back2.ma > b.dat
[ "$(grep -vc '^#' a.dat)" -eq 13 ] && cmp -s a.dat b.dat || die "moment arms of the scaled .osim differ: $(diff a.dat b.dat | head -3)"
near "$(awk '$1 == "joint" && $2 == "walker_knee_r" { v[++n] = $7 } END { printf "%.12f", v[1] - v[2] }' back.msk back2.msk)" 0 0 \
	"-o back.osim: the scaled knee frame, and every summary number and knee moment arm, as in the .msk"
expect_fail 1 "no/such" scalemodel -n -q -o no/such/o.osim
[ ! -e no/such/o.osim ] || die "output left behind"
if [ -w /dev/full ]; then expect_fail 1 "write" scalemodel -n -q -o /dev/full; fi
scalemodel -h | grep -q "^usage: scalemodel" || die "-h"; pass "-h"
