#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# seed_lcm.sh OUTDIR -- seed corpus of fuzz_lcm: valid messages of the three
# types (byte 0 picks the type: 0 msk_imu_t, 1 msk_excitation_t, 2 msk_state_t,
# 3 msk_torque_t;
# then the message after its fingerprint), with the names of the default
# model in share/models/default (muscles, coordinates) and the sensor names
# imu2angles reads.
set -eu
out=${1:?usage: seed_lcm.sh OUTDIR}
here=$(cd "$(dirname "$0")" && pwd)
share=${MSK_SHAREDIR:-$here/../../share}
. "$here/../lcmlog.sh"
mkdir -p "$out"
names() { awk -F'\t' '!/^#/ && NF > 1 { print $1 }' "$1" | head -n "$2"; }
mus=$(names "$share/models/default/muscles.tsv" 3)
crd=$(names "$share/models/default/coords.tsv" 3)
[ -n "$mus" ] && [ -n "$crd" ] || { echo "seed_lcm.sh: no muscle or coordinate names under $share/models/default" >&2; exit 1; }
HALF=0x3FE0000000000000 ONE=0x3FF0000000000000 NAN=0x7FF8000000000000
# msk_excitation_t of the first k muscles
for k in 0 1 3; do
	{ oct 1; be64 1700000000000000; dbl 0x3F847AE147AE147B; be32 $k
	  for m in $(echo $mus | tr ' ' '\n' | head -n $k); do str "$m"; done
	  i=0; while [ $i -lt $k ]; do dbl $HALF; i=$((i + 1)); done; } > "$out/exc_$k"
done
# msk_imu_t: quaternions only, then raw samples
imu() { # k quat|raw
	oct 0; be64 0; dbl $HALF; be32 "$1"
	i=0; for s in pelvis thigh shank; do [ $i -lt "$1" ] && str $s; i=$((i + 1)); done
	i=0; while [ $i -lt "$1" ]; do if [ "$2" = quat ]; then dbl $ONE; dbl 0; dbl 0; dbl 0; else dbl $NAN; dbl $NAN; dbl $NAN; dbl $NAN; fi; i=$((i + 1)); done
	for f in gyro accel mag; do i=0; while [ $i -lt "$1" ]; do
		if [ "$2" = quat ]; then dbl $NAN; dbl $NAN; dbl $NAN; else dbl 0; dbl 0; dbl $ONE; fi; i=$((i + 1)); done; done
}
imu 1 quat > "$out/imu_1q"; imu 3 quat > "$out/imu_3q"; imu 2 raw > "$out/imu_2r"
# msk_state_t: coordinates and muscles
for k in 0 2 3; do
	{ oct 2; be64 0; dbl $ONE; be32 $k
	  for c in $(echo $crd | tr ' ' '\n' | head -n $k); do str "$c"; done
	  i=0; while [ $i -lt $((2 * k)) ]; do dbl $HALF; i=$((i + 1)); done
	  be32 $k
	  for m in $(echo $mus | tr ' ' '\n' | head -n $k); do str "$m"; done
	  i=0; while [ $i -lt $((2 * k)) ]; do dbl $ONE; i=$((i + 1)); done; } > "$out/state_$k"
done
# msk_torque_t: torques on the first k coordinates
for k in 0 1 3; do
	{ oct 3; be64 0; dbl $HALF; be32 $k
	  for c in $(echo $crd | tr ' ' '\n' | head -n $k); do str "$c"; done
	  i=0; while [ $i -lt $k ]; do dbl $ONE; i=$((i + 1)); done; } > "$out/torque_$k"
done
