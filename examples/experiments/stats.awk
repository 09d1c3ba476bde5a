# SPDX-License-Identifier: BSD-2-Clause
# stats.awk -- n, mean, SD (n - 1), min and max of every numeric column of
# an msk table but the first (the run's key), one row per column, beside
# the value of the row whose key is "nominal" (excluded from the statistics):
#   awk -f stats.awk runs.tsv
# Columns keep their names and units: "# quantity n mean sd min max nominal".
BEGIN { FS = OFS = "\t"; CONVFMT = OFMT = "%.10g" }
/^##/ { next }
/^#/ { sub(/^# ?/, ""); nc = NF; for (i = 2; i <= NF; i++) name[i] = $i; next }
{
	if (NF != nc) { printf "stats.awk: %s:%d: %d fields, the header has %d\n", FILENAME, FNR, NF, nc > "/dev/stderr"; bad = 1; exit 1 }
	for (i = 2; i <= NF; i++)
		if ($i !~ /^[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$/) {
			printf "stats.awk: %s:%d: column '%s': bad number '%s'\n", FILENAME, FNR, name[i], $i > "/dev/stderr"; bad = 1; exit 1
		}
	if ($1 == "nominal") { for (i = 2; i <= NF; i++) nom[i] = $i; next }
	n++
	for (i = 2; i <= NF; i++) {
		x = $i + 0; s[i] += x
		if (n == 1 || x < lo[i]) lo[i] = x
		if (n == 1 || x > hi[i]) hi[i] = x
		v[i, n] = x
	}
}
END {
	if (bad) exit 1
	if (n < 2) { printf "stats.awk: %s: %d runs; the SD needs two\n", FILENAME, n > "/dev/stderr"; exit 1 }
	print "# quantity", "n", "mean", "sd", "min", "max", "nominal"
	for (i = 2; i <= nc; i++) {
		m = s[i] / n; ss = 0
		for (k = 1; k <= n; k++) ss += (v[i, k] - m) * (v[i, k] - m)   # two passes: no cancellation
		printf "%s\t%d\t%.10g\t%.10g\t%.10g\t%.10g\t%s\n", name[i], n, m, sqrt(ss / (n - 1)), lo[i], hi[i], (i in nom) ? nom[i] : "NaN"
	}
}
