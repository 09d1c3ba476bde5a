#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# bench_markerik.sh -- marker IK frames per second, whole process (read the
# model and the .trc, solve every frame warm-started, write the .mot): best of
# 3, goal >= 2000 frames/s.  Cases: the default model with its 39 markers on a
# generated 3000-frame motion (every free coordinate moving); with ../shared,
# the Hamner full-body model (83 markers, 29 free coordinates) on markers
# generated from OpenSim's own IK of the running trial, and on the real
# running trial (49 markers, 37 of them tasks).  The baseline in the same run
# is markerik -n 0 (read, evaluate, write: no solve).
# Needs MSK_BIN and MSK_SHAREDIR (make bench sets them).
B=${MSK_BIN:?}
T=$(mktemp -d "${TMPDIR:-/tmp}/msk-bench.XXXXXX") || exit 1
trap 'rm -rf "$T"' EXIT INT TERM
best() {   # best of 3: "wall_ms cpu_ms" of "$@" (cpu = user + system, from /usr/bin/time when present)
	b=; c=
	for i in 1 2 3; do
		t0=$(date +%s%N)
		if [ -x /usr/bin/time ]; then
			/usr/bin/time -f '%U %S' -o "$T/cpu" "$@" > /dev/null 2>&1 || { echo "bench_markerik: $* failed" >&2; return 1; }
		else
			"$@" > /dev/null 2>&1 || { echo "bench_markerik: $* failed" >&2; return 1; }
			echo "0 0" > "$T/cpu"
		fi
		t1=$(date +%s%N)
		ms=$(( (t1 - t0) / 1000000 ))
		cm=$(awk '{ printf "%d", ($1 + $2) * 1000 }' "$T/cpu")
		if [ -z "$b" ] || [ "$ms" -lt "$b" ]; then b=$ms; fi
		if [ -z "$c" ] || [ "$cm" -lt "$c" ]; then c=$cm; fi
	done
	echo "$b $c"
}
report() {   # NAME FRAMES "WALL CPU" "WALL0 CPU0"
	set -- "$1" "$2" $3 $4
	fps=$(awk -v n="$2" -v ms="$3" 'BEGIN { printf "%.0f", n / (ms > 0 ? ms : 1) * 1000 }')
	cfps=$(awk -v n="$2" -v ms="$4" 'BEGIN { printf "%.0f", n / (ms > 0 ? ms : 1) * 1000 }')
	v=ok; [ "$fps" -ge 2000 ] || v=SLOW
	printf 'markerik %s: %d frames, wall %d ms = %s frames/s (goal >= 2000: %s), CPU %d ms = %s frames/s; read/evaluate/write only (-n 0): wall %d ms, CPU %d ms; load %s\n' \
		"$1" "$2" "$3" "$fps" "$v" "$4" "$cfps" "$5" "$6" "$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null)"
}
awk 'BEGIN { OFS = "\t"; print "# time[s]\thip_flexion_r[deg]\thip_adduction_r[deg]\thip_rotation_r[deg]\tknee_angle_r[deg]\tankle_angle_r[deg]\tsubtalar_angle_r[deg]\tmtp_angle_r[deg]\thip_flexion_l[deg]\thip_adduction_l[deg]\thip_rotation_l[deg]\tknee_angle_l[deg]\tankle_angle_l[deg]\tsubtalar_angle_l[deg]\tmtp_angle_l[deg]";
	for (i = 0; i < 3000; i++) { t = i / 100; w = 2 * 3.141592653589793 * t;
		print t, 30 * sin(w), 5 * sin(2 * w), 10 * cos(w), 60 + 50 * sin(w), 15 * sin(w + 1), 10 * cos(w), 0, -30 * sin(w), -5 * sin(2 * w), -10 * cos(w), 60 - 50 * sin(w), -15 * sin(w + 1), -10 * cos(w), 0 } }' > "$T/motion.tsv"
"$B/mkmodel" -q -o "$T/default.msk" "$MSK_SHAREDIR/models/default" || exit 1
"$B/markerik" -m "$T/default.msk" -G "$T/motion.tsv" -o "$T/walk.trc" || exit 1
ms=$(best "$B/markerik" -q -m "$T/default.msk" -o "$T/out.mot" "$T/walk.trc") || exit 1
ms0=$(best "$B/markerik" -q -n 0 -m "$T/default.msk" -o "$T/out.mot" "$T/walk.trc") || exit 1
report "default model, 39 markers, 14 free coordinates" 3000 "$ms" "$ms0"
H=$(cd "$(dirname "$0")/../.." && pwd)/shared/reference/opensim/hamner_pipeline
if [ -f "$H/Setup_IK.xml" ]; then
	"$B/mkmodel" -q -i "$H/outputReference/subject02_registered.osim" -o "$T/reg.msk" 2>/dev/null || exit 1
	"$B/markerik" -m "$T/reg.msk" -G "$H/outputReference/ResultsIK/subject02_running_ik.mot" -o "$T/gen.trc" || exit 1
	n=$(sed -n 3p "$T/gen.trc" | cut -f3)
	ms=$(best "$B/markerik" -q -m "$T/reg.msk" -o "$T/out.mot" "$T/gen.trc") || exit 1
	ms0=$(best "$B/markerik" -q -n 0 -m "$T/reg.msk" -o "$T/out.mot" "$T/gen.trc") || exit 1
	report "Hamner full body, 83 markers, 29 free coordinates (markers from OpenSim's IK)" "$n" "$ms" "$ms0"
	ms=$(best "$B/markerik" -q -m "$T/reg.msk" -s "$H/Setup_IK.xml" -o "$T/out.mot") || exit 1
	ms0=$(best "$B/markerik" -q -n 0 -m "$T/reg.msk" -s "$H/Setup_IK.xml" -o "$T/out.mot") || exit 1
	report "Hamner running trial (Setup_IK.xml: 37 marker tasks present)" 600 "$ms" "$ms0"
else
	echo "markerik: no ../shared: Hamner cases skipped"
fi
