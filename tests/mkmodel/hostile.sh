# SPDX-License-Identifier: BSD-2-Clause
# Hostile or corrupt compiled models (.msk): every tool refuses them with
# exit 1 and a message naming the file and line -- never a crash (this test
# also runs under ASan/UBSan in make check) and never a hang (timeout 20).
# The edits are made here from share/models/default.msk.
. "$TESTDIR/../lib.sh"
M="$MSK_SHAREDIR/models/default.msk"
[ -f "$M" ] || die "no $M (run make build)"

# line number of the first line matching an awk pattern
lineof() { awk "$1 { print NR; exit }" "$M"; }
PT=$(lineof '$1 == "point"')                  # first path point (addbrev_r on the pelvis)
PW=$(lineof '$1 == "pathwrap"')
WR=$(lineof '$1 == "wrap"')
MU=$(lineof '$1 == "muscle"')
GR=$(lineof '$1 == "group"')
HIP=$(lineof '$1 == "joint" && $4 == "pelvis" && $5 == "femur_r"')
KNEE=$(lineof '$1 == "coord" && $2 == "knee_angle_r"')
TAL=$(lineof '$1 == "body" && $2 == "talus_r"')
for v in PT PW WR MU GR HIP KNEE TAL; do eval "[ -n \"\$$v\" ]" || die "default.msk has no line for $v"; done

# edit NAME LINE AWK-STATEMENT: x.msk = default.msk with the statement run on line LINE
edit() { awk -v L="$2" "NR == L { $3 } { print }" "$M" > "$1.msk" || die "edit $1"; }

# --- the reviewer's cases
edit cond "$PT" '$6 = 1'                       # conditional point, coordinate '-'
edit ptbody "$PT" '$2 = "-"'                   # point on body '-'
edit grp "$GR" '$3 = $3 + 1; $0 = $0 " -"'     # group member '-'
awk -v L="$TAL" 'NR == L { print "body orphan 1 0 0 0 0.1 0.1 0.1 0 0 0" } { print }' "$M" |
	awk -v L="$((PT + 1))" 'NR == L { $2 = "orphan" } { print }' > orphan.msk   # body with no joint, a point on it
edit jself "$HIP" '$4 = "femur_r"'             # joint whose parent is its own child
# --- the other unvalidated fields
edit ptype "$PT" '$6 = 7'
edit ptcoord "$PT" '$6 = 2; $10 = "no_such_coord"'   # moving point, unknown coordinate
edit pwmeth "$PW" '$3 = 5'
edit pwrange "$PW" '$4 = 99; $5 = 99'
edit quadax "$WR" '$14 = 3'
edit quadsg "$WR" '$15 = 0'
edit recruit "$MU" '$19 = 2'
edit onept "$MU" '$(NF - 1) = 1'               # a muscle path of one point
edit infrange "$KNEE" '$6 = "inf"'
edit nanmass "$TAL" '$3 = "nan"'
edit parent "$HIP" '$4 = "tibia_r"'            # parent after its child (a cycle through the knee)
head -n "$((PT + 1))" "$M" > trunc.msk         # cut in the middle of a path
edit unknown "$MU" '$0 = "frobnicate 1 2\n" $0'

check() { # NAME LINE WHAT
	for cmd in "momentarm -m ./$1.msk -j hip_flexion_r -r 0:10:5" "mkmodel -s -n ./$1.msk"; do
		# shellcheck disable=SC2086
		expect_fail 1 "\./$1\.msk:$2: .*$3" timeout 20 $cmd
	done
}
check cond "$PT" "conditional point needs a coordinate"
check ptbody "$PT" "point needs a body"
check grp "$GR" "group member needs a muscle"
check orphan "$TAL" "body orphan has no joint"
check jself "$HIP" "parent body femur_r must come before its child femur_r"
check ptype "$PT" "point type must be 0..2"
check ptcoord "$PT" "unknown coordinate 'no_such_coord'"
check pwmeth "$PW" "pathwrap method must be 0..2"
check pwrange "$PW" "pathwrap range 99"
check quadax "$WR" "quad_axis must be -1..2"
check quadsg "$WR" "quad_sign must be 1 or -1"
check recruit "$MU" "recruit must be 0..1"
check onept "$MU" "at least 2 points"
check infrange "$KNEE" "bad number 'inf' (must be finite)"
check nanmass "$TAL" "bad number 'nan' (must be finite)"
check parent "$HIP" "parent body tibia_r must come before its child femur_r"
check trunc "$((PT + 1))" "truncated path"
check unknown "$MU" "unknown record 'frobnicate'"

# the untouched copy loads, and so do huge (finite) ranges, OpenSim's +-1e5
cp "$M" same.msk
timeout 20 momentarm -m ./same.msk -j hip_flexion_r -r 0:10:5 > same.tsv || die "the untouched copy fails to load"
pass "untouched copy loads"
edit wide "$KNEE" '$5 = -1e5; $6 = 1e5'
timeout 20 mkmodel -q -s -n ./wide.msk > /dev/null || die "a coordinate range of +-1e5 is refused"
pass "coordinate range +-1e5 accepted"
exit 0
