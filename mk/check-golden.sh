#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# check-golden.sh FIGURES [GOLDEN] -- compare the figures mk/validate.sh wrote
# (figure<TAB>value) with their golden values and tolerances
# (share/data/validation_golden.tsv): one line per figure, "ok" or "MOVED";
# exit 1 when one crosses its bound or is missing, 0 when all hold.
set -u
F=${1:?usage: check-golden.sh FIGURES [GOLDEN]}
G=${2:-$(cd "$(dirname "$0")/.." && pwd)/share/data/validation_golden.tsv}
awk -F'\t' 'FNR == NR { if ($0 !~ /^#/ && NF >= 2) v[$1] = $2; next }
	/^#/ { next }
	{ n++; name = $1; want = $2; tol = $3; unit = $4
	  if (!(name in v)) { printf "MISSING %-40s golden %s %s\n", name, want, unit; bad++; next }
	  d = v[name] - want; if (d < 0) d = -d
	  st = (v[name] ~ /^[-+]?[0-9.]+([eE][-+]?[0-9]+)?$/ && d <= tol + 1e-12 * (want < 0 ? -want : want)) ? "ok" : "MOVED"
	  if (st != "ok") bad++
	  printf "%-5s %-40s %14s %s (golden %s, tolerance %s)\n", st, name, v[name], unit, want, tol }
	END { printf "%d of %d validation figures within their bounds\n", n - bad, n; exit bad > 0 }' "$F" "$G"
