# SPDX-License-Identifier: BSD-2-Clause
# Hostile .osim files for mkmodel -i, generated from tests/data/osim/leg4x.osim:
# DTD entities (a quadratic blow-up: 2 GB from a 227 kB file before; XXE),
# names with a space (written to a .msk no tool read back) or longer than
# 63 characters (cut short before), and libxml2's own messages formatted
# as "mkmodel: file:line: ...".  Each ends in exit 1 with one message line.
. "$TESTDIR/../lib.sh"
src="$TESTDIR/../data/osim/leg4x.osim"
[ -f "$src" ] || die "no $src"
one_line() { [ "$(wc -l < err.txt)" -eq 1 ] || die "more than one message line: $(cat err.txt)"; pass "one message line"; }

# an internal entity of 2 kB referenced 5000 times inside <mass>
awk 'NR == 1 { print; x = sprintf("%2000s", ""); gsub(/ /, "x", x)
	print "<!DOCTYPE OpenSimDocument [<!ENTITY a \"" x "\">]>"; next }
	/<mass>/ && !done { r = ""; for (i = 0; i < 5000; i++) r = r "\\&a;"; sub(/<mass>[^<]*</, "<mass>" r "<"); done = 1 }
	{ print }' "$src" > blow.osim
[ "$(wc -c < blow.osim)" -gt 20000 ] || die "blow.osim not generated"
if [ "${MSK_SAN:-0}" != 1 ]; then
	# plain build: 400 MB of address space is far more than any .osim needs
	( ulimit -v 400000; exec mkmodel -i blow.osim -o out.msk ) > out.txt 2> err.txt; rc=$?
else
	timeout 20 mkmodel -i blow.osim -o out.msk > out.txt 2> err.txt; rc=$?
fi
[ "$rc" -eq 1 ] || die "entity blow-up: exit $rc: $(cat err.txt)"
grep -q "^mkmodel: blow.osim:2: entity declaration 'a': .osim files take no DTD entities$" err.txt || die "entity blow-up: $(cat err.txt)"
[ ! -e out.msk ] || die "output written"
pass "internal entity refused at its declaration (blow.osim:2)"
one_line
# XXE: an external entity naming a local file, used in a name
awk 'NR == 1 { print; print "<!DOCTYPE OpenSimDocument [<!ENTITY e SYSTEM \"file:///etc/passwd\">]>"; next }
	{ sub(/<Body name="pelvis">/, "<Body name=\"pelvis\"><mass>\\&e;</mass>") } { print }' "$src" > xxe.osim
expect_fail 1 "^mkmodel: xxe.osim:2: entity declaration 'e'" mkmodel -i xxe.osim -o out.msk
grep -q "root:" err.txt out.txt && die "XXE: /etc/passwd was read"
one_line
# an entity reference with an external DTD that is never loaded
awk 'NR == 1 { print; print "<!DOCTYPE OpenSimDocument SYSTEM \"http://127.0.0.1:9/x.dtd\">"; next }
	{ sub(/<Model name="leg4x">/, "<Model name=\"\\&ext;\">") } { print }' "$src" > ext.osim
expect_fail 1 "^mkmodel: ext.osim:[0-9]*: entity reference 'ext': .osim files take no DTD entities" mkmodel -i ext.osim -o out.msk
one_line
# the five predefined entities and character references still read
sed 's|<Model name="leg4x">|<Model name="leg\&amp;4x\&#65;">|' "$src" > amp.osim
mkmodel -q -i amp.osim -o amp.msk 2> err.txt || die "predefined entity refused: $(cat err.txt)"
grep -q '^name leg&4xA$' amp.msk || die "model name: $(grep '^name' amp.msk)"
pass "&amp; and &#65; read as & and A"

# a muscle name with a space: refused, no output (before: written, unreadable)
sed 's|name="recfem_r"|name="rec fem_r"|' "$src" > space.osim
expect_fail 1 "^mkmodel: space.osim:[0-9]*: <Millard2012EquilibriumMuscle>: name 'rec fem_r' contains a space" mkmodel -i space.osim -o out.msk
[ ! -e out.msk ] || die "output written"
one_line
# 64 characters: refused (before: cut to 63, silently another name)
n63=$(printf 'm%062d' 0); n64="${n63}x"
sed "s|name=\"recfem_r\"|name=\"$n64\"|" "$src" > long.osim
expect_fail 1 "name '.*' is longer than 63 characters" mkmodel -i long.osim -o out.msk
[ ! -e out.msk ] || die "output written"
# 63 characters: kept whole, written and read back by the tools
sed "s|name=\"recfem_r\"|name=\"$n63\"|" "$src" > ok63.osim
mkmodel -q -i ok63.osim -o ok63.msk 2> err.txt || die "63-character name refused: $(cat err.txt)"
grep -q "^muscle $n63 " ok63.msk || die "63-character name not kept whole"
momentarm -m ./ok63.msk -j knee_angle_r -M "$n63" -r 0:10:10 > ma.tsv 2> err.txt || die "momentarm on the 63-character name: $(cat err.txt)"
[ "$(grep -vc '^#' ma.tsv)" -eq 2 ] || die "momentarm rows: $(cat ma.tsv)"
pass "a 63-character name is kept whole and read back"
# a model name with spaces and a tab: written with single spaces, read back
sed 's|<Model name="leg4x">|<Model name="my  leg\tmodel">|' "$src" > mname.osim
mkmodel -q -i mname.osim -o mname.msk 2> err.txt || die "model name with spaces: $(cat err.txt)"
grep -q '^name my leg model$' mname.msk || die "name record: $(grep '^name' mname.msk)"
mkmodel -q -n ./mname.msk 2> err.txt || die "model with a spaced name not read back: $(cat err.txt)"
pass "a model name with spaces round-trips"

# libxml2's own errors: "mkmodel: file:line: not XML: ..." on one line
sed '20s|<Body name="tibia_r">|<Body name="tibia_r"><oops>|' "$src" > tag.osim
expect_fail 1 "^mkmodel: tag.osim:[0-9]*: not XML: Opening and ending tag mismatch" mkmodel -i tag.osim -o out.msk
one_line
printf '<?xml version="1.0" encoding="FOO"?>\n<OpenSimDocument/>\n' > enc.osim
expect_fail 1 "^mkmodel: enc.osim:1: not XML: Unsupported encoding FOO$" mkmodel -i enc.osim -o out.msk
one_line
