# SPDX-License-Identifier: BSD-2-Clause
# simulate -F on the imported OpenSim models (../shared/reference/opensim;
# skipped without it): gait2392's and Rajagopal's ground_pelvis CustomJoint
# (pelvis_tilt/list/rotation, pelvis_tx/ty/tz, identity functions) is the
# free root, its coordinates read back from the body every step; Arnold's
# file welds its pelvis, which -F frees as on the default model.  Trunk
# locked (-K lumbar_*: no model has trunk muscles); no contact (none of the
# three files has contact geometry).  For each model:
#  - 1 s falling under gravity: the pelvis drops by g t^2/2 = 4.903 m
#    within 2 % (the system's centre of mass falls exactly at g, test_sim;
#    the pelvis origin differs by the body's swing about the COM: measured
#    4.898..4.924 m);
#  - 1 s of FES of iliacus_r and psoas_r (fesgen's train), free pelvis:
#    the step converges, h = 1 ms vs 0.25 ms within 0.5 deg on every
#    coordinate, and the right hip flexes relative to the pelvis by
#    20..120 deg more than in the fall without FES.
# Rajagopal's muscles with ignore_tendon_compliance true have a rigid
# tendon: the simulated fibre length of addbrev_r is the geometry's,
# sqrt((lmt - lts)^2 + (lopt sin alpha0)^2) with the file's numbers, at
# every row; soleus_r (false) keeps its elastic tendon (it differs).
. "$TESTDIR/../lib.sh"
ref=$SHARED/reference/opensim
[ -d "$ref" ] || skip "no ../shared/reference/opensim"
printf '# time[s]\n0\n1\n' > none.tsv
trunk=lumbar_extension,lumbar_bending,lumbar_rotation
C=time,pelvis,hip_flexion_r,hip_flexion_l,knee_angle_r,ankle_angle_r
maxdiff() {  # two runs -> the largest coordinate difference (deg; m for the translations)
	paste "$1" "$2" | awk -F'\t' '!/^#/ { n = NF / 2; for (i = 2; i <= n; i += 3) { d = $i - $(i + n); if (d < 0) d = -d; if (d > m) m = d } } END { print m + 0 }'
}
for f in Arnold2010_pelvisFixed gait2392_thelen2003muscle Rajagopal2016; do
	mkmodel -i "$ref/$f.osim" -o m.msk 2> err.txt || die "$f: $(cat err.txt)"
	simulate -z -F -K $trunk -m ./m.msk -d 0.01 -s $C none.tsv > p1.tsv 2> err.txt || die "$f free fall: $(tail -1 err.txt)"
	! grep -qi nan p1.tsv || die "$f: NaN in the fall"
	grep -q 'pelvis_ty\[m\]' p1.tsv || die "$f: no pelvis_ty column with -F"
	y0=$(col p1.tsv pelvis_ty | head -1); y1=$(col p1.tsv pelvis_ty | tail -1)
	drop=$(awk -v a="$y0" -v b="$y1" 'BEGIN { print a - b }')
	near "$drop" 4.903325 0.098 "$f: pelvis drop over 1 s, m (g t^2/2)"
	fesgen -m ./m.msk -g iliacus_r,psoas_r -t 1 -S > fes.tsv 2> err.txt || die "$f fesgen: $(cat err.txt)"
	simulate -z -F -K $trunk -m ./m.msk -d 0.01 -s $C fes.tsv > f1.tsv 2> err.txt || die "$f FES: $(tail -1 err.txt)"
	simulate -z -F -K $trunk -m ./m.msk -d 0.01 -k 0.00025 -s $C fes.tsv > f4.tsv 2> err.txt || die "$f FES h/4: $(tail -1 err.txt)"
	! grep -qi nan f1.tsv || die "$f: NaN in the FES run"
	d=$(maxdiff f1.tsv f4.tsv)
	awk -v d="$d" 'BEGIN { exit !(d < 0.5) }' || die "$f: free pelvis FES, h vs h/4 differ by $d"
	col p1.tsv hip_flexion_r > a.txt; col f1.tsv hip_flexion_r > b.txt
	pk=$(paste a.txt b.txt | awk '{ d = $2 - $1; if (NR == 1 || d > m) m = d } END { print m + 0 }')
	awk -v v="$pk" 'BEGIN { exit !(v > 20 && v < 120) }' || die "$f: free pelvis, FES flexed the right hip by $pk deg, want 20..120"
	pass "$f: free pelvis: drop $drop m in 1 s, FES h vs h/4 $d deg, right hip +$pk deg"
done

# the rigid tendon, from the file's own numbers
osim=$ref/Rajagopal2016.osim
par() { awk -v m="$1" -v t="$2" 'index($0, "<Millard2012EquilibriumMuscle name=\"" m "\"") { on = 1 }
	on && index($0, "<" t ">") { s = $0; sub(".*<" t ">[ ]*", "", s); sub("[ ]*</" t ">.*", "", s); print s; exit }
	on && /<\/Millard2012EquilibriumMuscle>/ { exit }' "$osim"; }
mkmodel -i "$osim" -o m.msk 2> err.txt || die "Rajagopal: $(cat err.txt)"
fesgen -m ./m.msk -g iliacus_r,psoas_r,addbrev_r -t 1 -S > fes.tsv 2> err.txt || die "fesgen: $(cat err.txt)"
simulate -z -F -K $trunk -m ./m.msk -d 0.01 -s time,addbrev_r.,soleus_r. fes.tsv > r.tsv 2> err.txt || die "Rajagopal FES: $(tail -1 err.txt)"
for mu in addbrev_r soleus_r; do
	[ "$(par $mu ignore_tendon_compliance)" = $([ $mu = addbrev_r ] && echo true || echo false) ] || die "$mu: unexpected ignore_tendon_compliance in the file"
	lo=$(par $mu optimal_fiber_length); ts=$(par $mu tendon_slack_length); al=$(par $mu pennation_angle_at_optimal)
	col r.tsv $mu.fibre_length > a.txt; col r.tsv $mu.mtu_length > b.txt
	d=$(paste a.txt b.txt | awk -v lo="$lo" -v ts="$ts" -v al="$al" '{ p = $2 / 100 - ts; h = lo * sin(al); e = $1 / 100 - sqrt(p * p + h * h); if (e < 0) e = -e; if (e > m) m = e } END { print m + 0 }')
	n=$(grep -vc '^#' r.tsv)
	if [ $mu = addbrev_r ]; then
		awk -v d="$d" 'BEGIN { exit !(d < 1e-9) }' || die "addbrev_r: fibre length off the rigid-tendon geometry by $d m"
		pass "Rajagopal addbrev_r (rigid tendon): fibre length = sqrt((lmt - lts)^2 + h^2) within $d m over $n rows"
	else
		awk -v d="$d" 'BEGIN { exit !(d > 1e-4) }' || die "soleus_r: fibre length on the rigid geometry ($d m): its tendon is elastic"
		pass "Rajagopal soleus_r (elastic tendon): fibre length differs from the rigid geometry by up to $d m"
	fi
done
# what the free root cannot take: some of its six coordinates locked, and a
# pose at the chart's gimbal lock (pelvis_list 90 deg: tilt and rotation
# turn about one axis) -- exit 1 with the joint named, no NaN row
mkmodel -i "$ref/gait2392_thelen2003muscle.osim" -o g.msk 2> err.txt || die "gait2392: $(cat err.txt)"
expect_fail 1 "joint ground_pelvis: 5 free coordinates from ground: not supported (a free root needs all six, or lock them all)" \
	simulate -q -z -F -K pelvis_list -m ./g.msk -t 0.05 none.tsv
expect_fail 1 "joint ground_pelvis: the free root's coordinates do not follow its pose (singular chart" \
	simulate -q -z -F -K $trunk -p pelvis_list=90 -m ./g.msk -t 0.05 none.tsv
! grep -qi nan out.txt || die "NaN row written at the gimbal lock"
