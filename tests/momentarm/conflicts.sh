# SPDX-License-Identifier: BSD-2-Clause
# -A (every coordinate at its default range) with -L or -D, which belong to one
# coordinate's sweep (-c): refused with a usage message (exit 2), not ignored.
. "$TESTDIR/../lib.sh"
expect_fail 2 "-A takes no -S" momentarm -A -M bfsh_r -S
expect_fail 2 "-A takes no -D" momentarm -A -M bfsh_r -D
momentarm -j knee_angle_r -M bfsh_r -S > one.tsv || die "-c with -L"
grep -q 'bfsh_r.length\[cm\]' one.tsv || die "-c -L: no length column"; pass "-L with -c still gives the length column"
exit 0
