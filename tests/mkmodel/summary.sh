# SPDX-License-Identifier: BSD-2-Clause
# The default model as the paper specifies it: 14 bodies with Table 3 masses,
# 88 muscle-tendon units with Table 4 forces (after the documented FDL
# correction), 20 ligament bundles.
. "$TESTDIR/../lib.sh"
mkmodel -s -n default > sum.tsv 2> err.txt || die "mkmodel -s failed: $(cat err.txt)"
v() { awk -F'\t' -v k="$1" '$1 == "## " k { split($2, a, " "); print a[1] }' sum.tsv; }
[ "$(v bodies)" = 14 ] || die "bodies: $(v bodies)"; pass "14 bodies"
[ "$(v muscles)" = 88 ] || die "muscles: $(v muscles)"; pass "88 muscle-tendon units"
grep -q '^## muscles	88 (right 44, left 44)' sum.tsv || die "44 per leg"; pass "44 per leg"
[ "$(v ligaments)" = 20 ] || die "ligaments: $(v ligaments)"; pass "20 ligament bundles"
# Table 3: torso, pelvis, then femur tibia patella talus calcaneus toe, R and L
table3=$(awk 'BEGIN { printf "%.6f", 26.8266 + 11.777 + 2 * (9.3014 + 3.7075 + 0.0862 + 0.1 + 1.25 + 0.2166) }')
near "$(v 'total_mass[kg]')" "$table3" 1e-6 "total mass = Table 3 sum"
# Table 4 maximum forces [N] (flexor digitorum longus printed 2274.4; PCSA 8.6289 cm^2 x 31.8 N/cm^2 = 274.4)
cat > table4.tsv <<'T4'
addbrev 303.994
addlong 399.499
addmagDist 324.2
addmagIsch 324.2
addmagMid 324.2
addmagProx 324.2
bflh 705.2
bfsh 315.8
edl 345.4
ehl 165
fdl 274.4
fhl 436.8
gaslat 606.4
gasmed 1308
gem 109
glmax1 546.1
glmax2 780.5
glmax3 526.1
glmed1 881.099
glmed2 616.5
glmed3 702
glmin1 180
glmin2 190
glmin3 215
grac 137.3
iliacus 621.9
pect 177
perbrev 305.9
perlong 653.299
pertert 90
piri 296
psoas 479.7
quadfem 253.99
recfem 848.8
sart 113.5
semimem 1162.7
semiten 301.9
soleus 3585.899
tfl 155
tibant 673.7
tibpost 905.599
vasint 1024.2
vaslat 2255.4
vasmed 1443.7
T4
n=0
while read -r name f0; do
	for s in r l; do
		got=$(awk -F'\t' -v m="${name}_$s" '$1 == m { print $3 }' sum.tsv)
		[ -n "$got" ] || die "muscle ${name}_$s missing"
		awk -v g="$got" -v w="$f0" 'BEGIN { exit !(g == w) }' || die "${name}_$s F0 $got, Table 4 $f0"
		n=$((n+1))
	done
done < table4.tsv
[ "$n" -eq 88 ] || die "checked $n muscles"
pass "F0 of all 88 units = Table 4"
