# SPDX-License-Identifier: BSD-2-Clause
# lib.sh -- helpers for the tool tests; source it: . "$TESTDIR/../lib.sh"
# Each test runs in a fresh temporary directory (its cwd).
set -u
PATH="$MSK_BIN:$PATH"; export PATH
N_OK=0
die() { echo "FAIL: $*" >&2; exit 1; }
pass() { N_OK=$((N_OK+1)); echo "ok $N_OK - $*"; }
# expect_fail CODE PATTERN cmd...   (runs cmd, checks exit code and stderr text)
expect_fail() {
	want=$1; pat=$2; shift 2
	"$@" > out.txt 2> err.txt; rc=$?
	[ "$rc" -eq "$want" ] || die "$*: exit $rc, want $want; stderr: $(cat err.txt)"
	grep -q -- "$pat" err.txt || die "$*: stderr lacks '$pat': $(cat err.txt)"
	pass "$* -> exit $want, '$pat'"
}
# near GOT WANT TOL LABEL   (absolute tolerance)
near() {
	# exactly one number: an empty value or a whole column never passes
	case $1 in
	*"
"*) die "$4: got several values ($(echo "$1" | wc -l) lines), want one number" ;;
	esac
	awk -v g="$1" -v w="$2" -v t="$3" 'BEGIN {
		if (g !~ /^[ \t]*[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?[ \t]*$/) exit 1
		d = g - w; if (d < 0) d = -d; exit !(d <= t) }' \
		|| die "$4: got '$1', want $2 +- $3"
	pass "$4: $1 ~ $2 (+- $3)"
}
# col FILE NAME -> prints the values of the column NAME (header match with or without unit)
col() {
	awk -F'\t' -v n="$2" '
		/^##/ { next }
		/^#/ { sub(/^# ?/, ""); for (i = 1; i <= NF; i++) { h = $i; sub(/\[.*$/, "", h); if ($i == n || h == n) c = i }; next }
		c { print $c }' "$1"
}
# contact_setup TEND: the standing set-up of the ground-contact tests (the
# default model, simulate -F -G): $lock, every coordinate without a range
# but lumbar's, both legs; $pose, knees and ankles at 22 deg; zero.tsv, no
# excitation up to TEND s; $hdr, a scene table's header; $low, the contact
# spheres' lowest point at the start (a floor far below: start.tsv, the
# per-sphere columns); $floor, 1 cm below it.
contact_setup() {
	share="$MSK_SHAREDIR/models/default"
	lock=$(awk -F'\t' '!/^#/ && $10 == "-" && $1 !~ /^lumbar/ { print $1 }' "$share/coords.tsv" | sed 's/_r$//' | awk '{ print $0 "_r," $0 "_l" }' | paste -sd, -)
	pose=knee_angle_r=22,knee_angle_l=22,ankle_angle_r=22,ankle_angle_l=22
	printf '# time[s]\tpsoas_r.excitation\n0\t0\n%s\t0\n' "$1" > zero.tsv
	hdr='# kind\tx[m]\ty[m]\tz[m]\tsx[m]\tsy[m]\tsz[m]\trz[deg]\trx[deg]\n'
	printf "$hdr"'floor\t0\t-1\t0\t-\t-\t-\t0\t0\n' > deep.tsv
	simulate -z -F -p $pose -K "$lock" -G deep.tsv -t 0 -s s1_,s2_,s3_,s4_,s5_,s6_ zero.tsv > start.tsv || die "start"
	low=$(awk -F'\t' '/^##/ { next } /^#/ { for (i = 1; i <= NF; i++) if ($i ~ /point_y/) c[i] = 1; next } { for (i in c) if (m == "" || $i < m) m = $i } END { printf "%.10g", m }' start.tsv)
	[ -n "$low" ] || die "no sphere points"
	floor=$(awk -v l="$low" 'BEGIN { printf "%.10g", l - 0.01 }')
}
# skip REASON  (exit 77: counted as skipped, not failed)
skip() { echo "skipped: $*"; exit 77; }
# the reference material beside the clone (../shared), when present
SHARED=$(cd "$TESTDIR/../../.." 2>/dev/null && pwd)/shared
# same_data A B: the files are the same apart from their provenance lines
# (the "## <command>  # msk VERSION" line every tool writes first)
same_data() { grep -v '  # msk [0-9.]*$' "$1" > "$1.nocmd"; grep -v '  # msk [0-9.]*$' "$2" > "$2.nocmd"; cmp -s "$1.nocmd" "$2.nocmd"; }
# nomuscle_model DIR: the default model's tables without muscles and
# ligaments (rigid-body dynamics only: invdyn's moments have no muscles)
nomuscle_model() {
	cp -r "$MSK_SHAREDIR/models/default" "$1" || die "no $MSK_SHAREDIR/models/default"
	for f in muscles paths fibres ligaments lpaths pathwraps groups; do
		[ -f "$1/$f.tsv" ] && { grep '^#' "$1/$f.tsv" > "$1/$f.tsv.tmp"; mv "$1/$f.tsv.tmp" "$1/$f.tsv"; }
	done
}

# opensim_python: ROOT (the source tree) and PY (build/venv-opensim's python
# with OpenSim 4.6 from PyPI, made by mk/opensim.sh), or skip the test
opensim_python() {
	ROOT=$(cd "$TESTDIR/../.." && pwd)
	PY=$(cd "$ROOT" && MSK_OSIM_VENV=$ROOT/build/venv-opensim sh mk/opensim.sh) || skip "OpenSim (pip install opensim) cannot be installed"
}
