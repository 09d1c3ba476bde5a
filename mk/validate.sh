#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# validate.sh -- the validation figures of `make report`, computed by the
# tools, one per line: "figure<TAB>value".  mk/check-golden.sh compares them
# with share/data/validation_golden.tsv; make check (tests/report) and make
# report both do, so a change that moves one fails.  The same set-ups as
# mk/report.d (Table 8: hip 0, ankle 0; Table 9: knee hip 70 ankle 0, ankle
# knee 80; Fig. 15: fesgen -g hip-flexion | simulate, 1 s; Table 10: the
# shipped normal-gait fit re-simulated).  Needs MSK_BIN (MSK_SHAREDIR
# optional).  Usage: validate.sh [WORKDIR]
set -eu
B=${MSK_BIN:?}
W=${1:-$(mktemp -d "${TMPDIR:-/tmp}/msk-validate.XXXXXX")}
mkdir -p "$W"
col() { awk -F'\t' -v n="$2" '/^##/ { next } /^#/ { sub(/^# ?/, ""); for (i = 1; i <= NF; i++) { h = $i; sub(/\[.*$/, "", h); if (h == n) c = i }; next } c { print $c }' "$1"; }
# peak NAME FILE XCOL YCOL SIGN [XNAME]: "NAME.peak value", "NAME.XNAME x" (XNAME: angle)
peak() { col "$2" "$3" > "$W/.x"; col "$2" "$4" | paste "$W/.x" - |
	awk -F'\t' -v s="$5" -v n="$1" -v x="${6:-angle}" '{ v = s * $2; if (NR == 1 || v > m) { m = v; a = $1 } } END { printf "%s.peak\t%.10g\n%s.%s\t%.10g\n", n, m, n, x, a }'; }
"$B/momentarm" -j knee_angle_r -r 0:120:1 -M bfsh_r,bflh_r,gaslat_r,gasmed_r,grac_r,sart_r,semimem_r,semiten_r > "$W/ma.tsv"
for mu in bfsh bflh gaslat gasmed grac sart semimem semiten; do peak "table8.$mu" "$W/ma.tsv" knee_angle_r ${mu}_r 1; done
KP=hip_flexion_r=70,ankle_angle_r=0
"$B/isometric" -g knee-flexion -r 0:120:1 -p $KP > "$W/kf.tsv"
"$B/isometric" -g knee-extension -r 0:120:1 -p $KP > "$W/ke.tsv"
"$B/isometric" -g ankle-dorsiflexion -r -40:30:0.5 -p knee_angle_r=80 > "$W/ad.tsv"
"$B/isometric" -M ankle-plantarflexion,gasmed_r,tibpost_r -j ankle_angle_r -r -40:30:0.5 -p knee_angle_r=80 > "$W/ap.tsv"
peak table9.knee-flexion "$W/kf.tsv" knee_angle_r moment 1
peak table9.knee-extension "$W/ke.tsv" knee_angle_r moment -1
peak table9.ankle-dorsiflexion "$W/ad.tsv" ankle_angle_r moment 1
peak table9.ankle-plantarflexion "$W/ap.tsv" ankle_angle_r moment -1
"$B/fesgen" -g hip-flexion | "$B/simulate" -m default -s time,hip_flexion_r > "$W/fig15.tsv"
peak fig15.hip_flexion_r "$W/fig15.tsv" time hip_flexion_r 1 time
S=${MSK_SHAREDIR:-$(cd "$(dirname "$0")/.." && pwd)/share}
"$B/gaitfit" -F -T normal -i "$S/data/fit_normal_excitation.tsv" -n 0 -o "$W/fit.tsv" > "$W/t10.tsv"
awk -F'\t' '!/^#/ { printf "table10.normal.%s.rmse\t%.10g\n", $2, $4 }' "$W/t10.tsv"
