# SPDX-License-Identifier: BSD-2-Clause
# Muscle groups of an imported model: the file's own force-set groups
# (ObjectGroup), a groups table given to fesgen/gaitfit with -x FILE, and the
# paper's Table 7 groups mapped by name when the model has every muscle they
# name (Arnold's names; ../shared part skipped without it).  A groups table
# naming a muscle the model lacks: file:line:col, exit 1.
. "$TESTDIR/../lib.sh"
src="$TESTDIR/../data/osim/leg4x.osim"
mkmodel -i "$src" -o leg.msk 2> err.txt || die "leg4x: $(cat err.txt)"
grep -q "^group knee_ext_r 1 " leg.msk || die "file's group not in the .msk: $(grep '^group' leg.msk)"
grep -q "Table 7 groups not mapped" err.txt || die "Table 7 on leg4x: $(cat err.txt)"
pass "leg4x: its ObjectGroup knee_ext_r kept; Table 7 not mapped (one muscle)"
fesgen -m ./leg.msk -g knee_ext_r -t 0.01 -d 0.005 > f.tsv 2> err.txt || die "fesgen -g knee_ext_r: $(cat err.txt)"
[ "$(awk '!/^#/ { print $2; exit }' f.tsv)" = 1 ] || die "knee_ext_r not stimulated: $(cat f.tsv)"
pass "fesgen drives the file's group"
printf '# group\tmuscle\nquads\trecfem_r\n' > g.tsv
fesgen -m ./leg.msk -x g.tsv -g quads_r -t 0.01 -d 0.005 > f.tsv 2> err.txt || die "fesgen -x: $(cat err.txt)"
[ "$(awk '!/^#/ { print $2; exit }' f.tsv)" = 1 ] || die "quads_r not stimulated: $(cat f.tsv)"
pass "fesgen -x g.tsv: the table's group (side from the muscle: quads_r)"
expect_fail 1 "unknown muscle or group 'quads_r'" fesgen -m ./leg.msk -g quads_r -t 0.01
printf '# group\tmuscle\nquads\trecfem_r\nquads\tvaslat_r\n' > bad.tsv
expect_fail 1 "^fesgen: bad.tsv:3:2: unknown muscle 'vaslat_r'" fesgen -m ./leg.msk -x bad.tsv -g recfem_r -t 0.01
expect_fail 1 "^gaitfit: bad.tsv:3:2: unknown muscle 'vaslat_r'" gaitfit -F -m ./leg.msk -x bad.tsv -T normal -o fit.tsv
[ ! -e fit.tsv ] || die "gaitfit wrote output"
expect_fail 1 "nosuch.tsv" fesgen -m ./leg.msk -x nosuch.tsv -g recfem_r -t 0.01

ref=$SHARED/reference/opensim
[ -d "$ref" ] || skip "no ../shared/reference/opensim"
mkmodel -i "$ref/Arnold2010_pelvisFixed.osim" -o arnold.msk 2> err.txt || die "Arnold: $(cat err.txt)"
grep -q "Table 7 groups mapped by muscle name" err.txt || die "Table 7 on Arnold: $(cat err.txt)"
# hip-flexion_r is the Table 7 rows of groups.tsv, the file's hip_flex_r its own
want=$(awk -F'\t' '$1 == "hip-flexion" { n++ } END { print n }' "$MSK_SHAREDIR/models/default/groups.tsv")
grep -q "^group hip-flexion_r $want " arnold.msk || die "hip-flexion_r: $(grep '^group hip-flexion' arnold.msk)"
grep -q "^group hip_flex_r " arnold.msk || die "the file's hip_flex_r lost"
fesgen -m ./arnold.msk -g hip-flexion -t 0.01 -d 0.005 > f.tsv 2> err.txt || die "fesgen -g hip-flexion on Arnold: $(cat err.txt)"
on=$(awk '!/^#/ { for (i = 2; i <= NF; i++) s += $i; print s; exit }' f.tsv)
[ "$on" = "$want" ] || die "hip-flexion on Arnold: $on muscles on, want $want"
pass "Arnold: fesgen -g hip-flexion stimulates the $want Table 7 hip flexors"
for f in Rajagopal2016 gait2392_thelen2003muscle; do
	mkmodel -i "$ref/$f.osim" -o r.msk 2> err.txt || die "$f: $(cat err.txt)"
	grep -q "Table 7 groups not mapped" err.txt || die "$f: Table 7 claimed: $(cat err.txt)"
	[ "$(grep -c '^group ' r.msk)" -gt 20 ] || die "$f: its own groups lost"
done
pass "Rajagopal and gait2392: their own groups, Table 7 not mapped (other muscle names)"
# gaitfit -F on the imported Arnold model finds its hip-flexion_r (before: "no group")
# (one evaluation: the fit stops with "did not converge" and writes its best)
gaitfit -F -m ./arnold.msk -T normal -n 1 -o fit.tsv > /dev/null 2> err.txt
grep -q "group" err.txt && die "gaitfit -F on Arnold: $(cat err.txt)"
grep -q "did not converge (maximum evaluations reached after 1 evaluations" err.txt || die "gaitfit -F on Arnold: $(cat err.txt)"
[ -s fit.tsv ] || die "gaitfit -F wrote nothing"
pass "gaitfit -F runs on the imported Arnold model"
