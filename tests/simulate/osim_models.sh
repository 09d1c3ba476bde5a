# SPDX-License-Identifier: BSD-2-Clause
# simulate and fesgen on imported OpenSim models (../shared/reference/opensim;
# skipped without it), each with its muscle classes' own curves: Arnold 2010
# (pelvis fixed in the file; its left hip's adduction and rotation are
# written as -q about +x/+y), gait2392 (knee translations as splines of the
# knee angle) and Rajagopal 2016 (Millard muscles), with the trunk locked
# (-K lumbar_*: no model has trunk muscles, the torso would fold over) and,
# for the last two, the pelvis too, as the paper's experiments hold it.
#  - 1 s hanging under gravity, no excitation: runs (simulate itself stops on
#    NaN, runaway speed or kinetic energy above 1e5 J), no NaN, every speed
#    below 1000 deg/s after the first 0.2 s (the leg settles on its passive
#    muscles), and the step converges: h = 1 ms vs 0.25 ms within 0.5 deg;
#  - 1 s of FES of iliacus_r and psoas_r (fesgen's default train: on for the
#    whole second): the right hip flexes by 20..120 deg more than it hangs
#    (the paper's Fig. 15, nine hip flexors on the default model: 73 deg;
#    two flexors here) while the unstimulated left hip stays within 5 deg of
#    its passive run.
. "$TESTDIR/../lib.sh"
ref=$SHARED/reference/opensim
[ -d "$ref" ] || skip "no ../shared/reference/opensim"
printf '# time[s]\n0\n1\n' > none.tsv
trunk=lumbar_extension,lumbar_bending,lumbar_rotation
lock=$trunk,pelvis_tilt,pelvis_list,pelvis_rotation,pelvis_tx,pelvis_ty,pelvis_tz
C=time,hip_flexion_r,hip_flexion_l,knee_angle_r,ankle_angle_r
maxdiff() {  # two runs -> the largest coordinate difference, deg
	paste "$1" "$2" | awk -F'\t' '!/^#/ { n = NF / 2; for (i = 2; i <= n; i += 3) { d = $i - $(i + n); if (d < 0) d = -d; if (d > m) m = d } } END { print m + 0 }'
}
# coldiff A B NAME: the largest (B - A) of column NAME, and with abs: |B - A|
coldiff() {
	col "$1" "$3" > a.txt; col "$2" "$3" > b.txt
	paste a.txt b.txt | awk -F'\t' -v abs="${4:-}" '{ d = $2 - $1; if (abs != "" && d < 0) d = -d; if (NR == 1 || d > m) m = d } END { print m + 0 }'
}
for f in Arnold2010_pelvisFixed gait2392_thelen2003muscle Rajagopal2016; do
	case $f in Arnold*) K="-K $trunk" ;; *) K="-K $lock" ;; esac
	mkmodel -i "$ref/$f.osim" -o m.msk 2> err.txt || die "$f: $(cat err.txt)"
	simulate -z $K -m ./m.msk -d 0.01 -s $C none.tsv > p1.tsv 2> err.txt || die "$f passive: $(tail -1 err.txt)"
	simulate -z $K -m ./m.msk -d 0.01 -k 0.00025 -s $C none.tsv > p4.tsv 2> err.txt || die "$f passive h/4: $(tail -1 err.txt)"
	! grep -qi nan p1.tsv || die "$f: NaN in the passive run"
	n=$(grep -vc '^#' p1.tsv); [ "$n" -ge 100 ] || die "$f: $n rows, want 101"
	v=$(awk -F'\t' '!/^#/ && $1 > 0.2 { for (i = 3; i <= NF; i += 3) { s = $i < 0 ? -$i : $i; if (s > m) m = s } } END { print m + 0 }' p1.tsv)
	awk -v v="$v" 'BEGIN { exit !(v < 1000) }' || die "$f: speed $v deg/s after 0.2 s"
	d=$(maxdiff p1.tsv p4.tsv)
	awk -v d="$d" 'BEGIN { exit !(d < 0.5) }' || die "$f: h vs h/4 differ by $d deg"
	pass "$f: 1 s under gravity, largest speed after 0.2 s $v deg/s, h vs h/4 $d deg"
	fesgen -m ./m.msk -g iliacus_r,psoas_r -t 1 -S > fes.tsv 2> err.txt || die "$f fesgen: $(cat err.txt)"
	simulate -z $K -m ./m.msk -d 0.01 -s $C fes.tsv > f1.tsv 2> err.txt || die "$f FES: $(tail -1 err.txt)"
	! grep -qi nan f1.tsv || die "$f: NaN in the FES run"
	pk=$(coldiff p1.tsv f1.tsv hip_flexion_r)
	awk -v v="$pk" 'BEGIN { exit !(v > 20 && v < 120) }' || die "$f: FES of the right hip flexors flexed the hip by $pk deg, want 20..120"
	dl=$(coldiff p1.tsv f1.tsv hip_flexion_l abs)
	awk -v v="$dl" 'BEGIN { exit !(v < 5) }' || die "$f: the unstimulated left hip moved $dl deg"
	pass "$f: FES of iliacus_r + psoas_r flexes the right hip by $pk deg at peak, left hip within $dl deg"
done
