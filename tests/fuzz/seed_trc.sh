#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# seed_trc.sh OUTDIR -- seed corpus for fuzz_trc: a generated .trc of the
# default model (markerik -G), variants with gaps, other units, a short line,
# and a header alone.  Needs MSK_BIN and MSK_SHAREDIR.
[ $# -ge 1 ] || { echo "usage: seed_trc.sh OUTDIR (a seed generator, not a test)"; exit 77; }
out=$1; mkdir -p "$out" || exit 1
B=${MSK_BIN:?}
printf '# time[s]\thip_flexion_r[deg]\tknee_angle_r[deg]\n0\t0\t10\n0.01\t5\t20\n0.02\t10\t30\n' > "$out/m.tsv"
"$B/markerik" -G "$out/m.tsv" -o "$out/walk.trc" || exit 1
rm -f "$out/m.tsv"
sed '3s/\tmm\t/\tm\t/' "$out/walk.trc" > "$out/metres.trc"
awk -F'\t' -v OFS='\t' 'NR == 8 { $3 = ""; $4 = ""; $5 = "" } NR == 9 { NF = 10 } { print }' "$out/walk.trc" > "$out/gaps.trc"
head -6 "$out/walk.trc" > "$out/header.trc"
