# SPDX-License-Identifier: BSD-2-Clause
# Every example in the README and in each tool's man page (section 1,
# EXAMPLES) runs as written: the README's build/bin/... lines from a folder
# where build/ is this build and MSK_SHAREDIR is unset (the tools find the
# source tree's share/ themselves); each man page's commands in order in one
# folder of its own (earlier examples make the files later ones read), the
# tools on PATH.  (Section 5 pages show file contents, not commands.)  Run in
# the plain build only: the README's full gait fit takes ~20 s there.
. "$TESTDIR/../lib.sh"
[ "${MSK_SAN:-0}" = 1 ] && skip "documentation examples run in the plain build"
ROOT=$(cd "$TESTDIR/../.." && pwd)
BUILD=$(cd "$MSK_BIN/.." && pwd)
# README: indented lines starting with build/bin/, joined at trailing backslashes,
# run from a folder that looks like the source tree (build/, tests/)
mkdir readme && ln -s "$BUILD" readme/build && ln -s "$ROOT/tests" readme/tests   # the source tree, outputs kept apart
awk '/^    build\/bin\// { c = 1 } c { l = substr($0, 5); if (l ~ /\\$/) { sub(/\\$/, "", l); cmd = cmd l; next } print cmd l; cmd = ""; c = 0 }' \
	"$ROOT/README.md" > readme.cmds
n=$(grep -c . readme.cmds)
[ "$n" -ge 5 ] || die "only $n README commands found"
while IFS= read -r cmd; do
	(cd readme && env -u MSK_SHAREDIR sh -c "$cmd" > /dev/null 2> ../err.txt) || die "README: '$cmd' fails: $(tail -3 err.txt)"
done < readme.cmds
pass "the README's $n commands run as written (no MSK_SHAREDIR)"
# man pages: .nf/.fi, .EX/.EE and .RS/.RE blocks of EXAMPLES, and ".B tool ..." lines
tools=$(ls "$MSK_BIN" | tr '\n' '|' | sed 's/|$//')
for page in "$ROOT"/man/*.1; do
	p=$(basename "$page" .1)
	mkdir "man_$p"
	awk -v tools="^($tools)( |$)" '
		/^\.SH EXAMPLES/ { ex = 1; next } /^\.SH/ { ex = 0 } !ex { next }
		/^\.(nf|EX|RS)/ { blk = 1; next } /^\.(fi|EE|RE)/ { blk = 0; next }
		{ line = $0; isb = 0 }
		/^\.B / { line = substr($0, 4); isb = 1 }
		!blk && !isb { next }
		/^\./ && !isb { next }
		{ gsub(/\\e/, "\\", line); gsub(/\\-/, "-", line); gsub(/\\\(aq/, "'"'"'", line); gsub(/\\&/, "", line)
		  if (line ~ /\\$/) { sub(/\\$/, "", line); cmd = cmd line; next }
		  cmd = cmd line; if (cmd ~ tools || cmd ~ /^(printf|awk|cut|paste|head) /) print cmd; cmd = "" }' "$page" > "$p.cmds"
	k=$(grep -c . "$p.cmds")
	[ "$k" -ge 1 ] || die "$p(1): no examples found"
	while IFS= read -r cmd; do
		(cd "man_$p" && PATH="$MSK_BIN:$PATH" env -u MSK_SHAREDIR sh -c "$cmd" > /dev/null 2> ../err.txt) ||
			die "$p(1) example '$cmd' fails: $(tail -3 err.txt)"
	done < "$p.cmds"
	pass "$p(1): its $k examples run as written"
done
