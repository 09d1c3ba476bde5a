#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# run.sh -- run every unit test (TAP) and every tool test (tests/<tool>/*.sh).
# Needs MSK_BIN (tool binaries), MSK_UNIT (unit-test binaries), MSK_SHAREDIR.
# Prints one line per test and closes with "N passed, N failed".
cd "$(dirname "$0")/.." || exit 1
pass=0; fail=0; skip=0; failed=""
tmp=$(mktemp -d "${TMPDIR:-/tmp}/msk-test.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT INT TERM
for t in "$MSK_UNIT"/test_*; do
	[ -x "$t" ] || continue
	n=$(basename "$t")
	if (cd "$tmp" && timeout 300 "$t") > "$tmp/$n.out" 2>&1; then
		pass=$((pass+1)); echo "PASS unit/$n ($(grep -c '^ok' "$tmp/$n.out") checks)"
	else
		fail=$((fail+1)); failed="$failed unit/$n"; echo "FAIL unit/$n"
		grep -v '^ok' "$tmp/$n.out" | head -40
	fi
done
for t in tests/*/*.sh; do
	[ -f "$t" ] || continue
	case "$t" in tests/unit/*|tests/fuzz/*) continue ;; esac   # fuzz/: seed scripts (make fuzz, make check's fuzz step)
	n=${t#tests/}
	d="$tmp/$(echo "$n" | tr / _)"; mkdir -p "$d"
	(cd "$d" && TESTDIR="$OLDPWD/$(dirname "$t")" timeout 300 sh "$OLDPWD/$t") > "$d.out" 2>&1
	rc=$?
	if [ "$rc" -eq 0 ]; then
		pass=$((pass+1)); echo "PASS $n"
	elif [ "$rc" -eq 77 ]; then
		skip=$((skip+1)); echo "SKIP $n: $(tail -1 "$d.out")"
	else
		fail=$((fail+1)); failed="$failed $n"; echo "FAIL $n"; tail -40 "$d.out"
	fi
done
[ -z "$failed" ] || echo "failed:$failed"
echo "$pass passed, $fail failed, $skip skipped"
[ "$fail" -eq 0 ]
