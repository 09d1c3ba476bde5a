# SPDX-License-Identifier: BSD-2-Clause
# peak.awk -- the largest value of one column of an msk table and the time
# (first column) it is reached at, as they are written (no reformatting):
#   awk -v col=hip_flexion_r -f peak.awk run.tsv      ->  85.42<TAB>0.62
# The column is found by name in the '#' header (with or without its unit);
# the first of equal peaks counts.  Exit 1 with a message when the column is
# missing, a value is not a number, or the table has no rows.
BEGIN { FS = "\t"; c = 0; n = 0 }
/^##/ { next }
/^#/ {
	sub(/^# ?/, "")
	for (i = 1; i <= NF; i++) { h = $i; sub(/\[.*$/, "", h); if ($i == col || h == col) c = i }
	if (!c) { printf "peak.awk: %s: no column '%s'\n", FILENAME, col > "/dev/stderr"; bad = 1; exit 1 }
	next
}
{
	if (!c) { printf "peak.awk: %s:%d: data before the '#' header\n", FILENAME, FNR > "/dev/stderr"; bad = 1; exit 1 }
	if ($c !~ /^[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$/) {
		printf "peak.awk: %s:%d: column '%s': bad number '%s'\n", FILENAME, FNR, col, $c > "/dev/stderr"; bad = 1; exit 1
	}
	if (n == 0 || $c + 0 > best + 0) { best = $c; t = $1 }
	n++
}
END {
	if (bad) exit 1
	if (n == 0) { printf "peak.awk: %s: no rows\n", FILENAME > "/dev/stderr"; exit 1 }
	printf "%s\t%s\n", best, t
}
