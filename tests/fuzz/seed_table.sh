#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# seed_table.sh OUTDIR -- seed corpus for fuzz_table: the default model's
# tables and the data tables in share/, plus small TSV and .sto cases built
# here (units, NaN, CRLF, comments, an OpenSim header).
set -eu
out=$1; mkdir -p "$out"
root=$(cd "$(dirname "$0")/../.." && pwd)
for f in "$root"/share/models/default/*.tsv "$root"/share/data/*.tsv; do
	[ -f "$f" ] || continue
	# the first 200 lines: big enough to cover the format, small enough to mutate fast
	head -n 200 "$f" > "$out/$(basename "$f")"
done
printf '# time[ms]\tx[mm]\ty[deg]\n## c\n0\t1\tNaN\n1\t2\tnan\n2\t3\tNA\n' > "$out/units.tsv"
printf '# time[s]\ta\r\n0\t1\r\n1\t2\r\n' > "$out/crlf.tsv"
printf 'name\nversion=1\nnRows=2\nnColumns=2\ninDegrees=yes\nendheader\ntime\tknee_angle_r\n0\t10\n0.01\t11\n' > "$out/small.mot"
printf '# a\tb\n1\t2\n3' > "$out/trunc.tsv"
