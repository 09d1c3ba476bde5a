# SPDX-License-Identifier: BSD-2-Clause
# table9.sh -- the paper's Table 9: peak maximum isometric joint moments.
# Expected values: share/data/validation_paper.tsv (paper's model and Arnold 2010,
# as the paper prints them).  Pass: within 15 % and 12 deg of either.
# Set-ups (paper text): knee at hip flexion 70 deg, ankle 0; ankle at knee flexion 80 deg.
# Muscle sets: the model groups (Table 7), except plantarflexion: Table 7 (as read)
# has no gastrocnemius medialis nor tibialis posterior; with the Table 7 set msk
# gives 153 N*m (-21 % of the paper's 194, -29 % of Arnold's 215), with gasmed_r and
# tibpost_r added 190 N*m.  The paper's 194 N*m cannot come without gasmed (1308 N),
# so the Table 7 list is taken as incomplete there (see the data file's notes).
. "$TESTDIR/../lib.sh"
D="$TESTDIR/../../share/data/validation_paper.tsv"
[ -f "$D" ] || die "missing $D"
ref() { awk -F'\t' -v i="$1" -v s="$2" '!/^#/ && $1 == 9 && $2 == i && $3 == s { print $4, $5 }' "$D"; }
# peak SIGN FILE -> "value angle" of the largest SIGN*moment
peak() { awk -F'\t' -v s="$1" '/^#/ { next } { v = s * $2; if (n++ == 0 || v > m) { m = v; a = $1 } } END { print m, a }' "$2"; }
check() {   # item got_value got_angle
	ok=""
	for src in paper arnold; do
		set -- "$1" "$2" "$3" $(ref "$1" $src)
		[ $# -eq 5 ] || die "$1: no $src row in $D"
		if awk -v g="$2" -v ga="$3" -v w="$4" -v wa="$5" 'BEGIN { d = g - w; if (d < 0) d = -d; e = ga - wa; if (e < 0) e = -e; exit !(d <= 0.15 * w && e <= 12) }'; then
			ok="$ok $src($4 at $5)"
		fi
		set -- "$1" "$2" "$3"
	done
	[ -n "$ok" ] || die "$1: msk peak $2 N*m at $3 deg is not within 15 % / 12 deg of the paper or Arnold: $(ref "$1" paper) / $(ref "$1" arnold)"
	pass "$1: msk $2 N*m at $3 deg matches$ok"
}
isometric -g knee-flexion -r 0:120:1 -p hip_flexion_r=70,ankle_angle_r=0 > kf.tsv || die "isometric knee-flexion"
isometric -g knee-extension -r 0:120:1 -p hip_flexion_r=70,ankle_angle_r=0 > ke.tsv || die "isometric knee-extension"
isometric -g ankle-dorsiflexion -r -40:30:0.5 -p knee_angle_r=80 > df.tsv || die "isometric ankle-dorsiflexion"
isometric -M ankle-plantarflexion,gasmed_r,tibpost_r -j ankle_angle_r -r -40:30:0.5 -p knee_angle_r=80 > pf.tsv || die "isometric plantarflexion"
check knee-flexion $(peak 1 kf.tsv)
check knee-extension $(peak -1 ke.tsv)
check ankle-dorsiflexion $(peak 1 df.tsv)
check ankle-plantarflexion $(peak -1 pf.tsv)
# the knee flexion group of Table 7: seven muscles, no placeholder
grep "^# " kf.tsv | grep -q "bflh_r.*bfsh_r.*gaslat_r.*grac_r.*sart_r.*semimem_r.*semiten_r" || die "knee-flexion columns: $(grep "^# " kf.tsv)"
pass "knee-flexion group = Table 7 (bflh bfsh gaslat grac sart semimem semiten)"
# total = active + passive = sum of the muscle columns, on every row
awk -F'\t' '/^#/ { next } { s = 0; for (i = 5; i <= NF; i++) s += $i; d1 = $2 - $3 - $4; d2 = $2 - s; if (d1 < 0) d1 = -d1; if (d2 < 0) d2 = -d2; if (d1 > 1e-6 || d2 > 1e-6) { print "row " NR; exit 1 } }' kf.tsv || die "kf.tsv: moment != active + passive or != sum of muscles"
pass "moment = active + passive = sum of the muscle columns"
# signs: flexors flex (positive), extensors extend (negative), plantarflexors negative
[ "$(awk -F'\t' '!/^#/ && $2 < 0' kf.tsv | wc -l)" -eq 0 ] || die "knee flexion moment negative somewhere"
[ "$(awk -F'\t' '!/^#/ && $2 > 0' ke.tsv | wc -l)" -eq 0 ] || die "knee extension moment positive somewhere"
pass "signs: knee flexors >= 0, extensors <= 0 about +knee_angle_r"
