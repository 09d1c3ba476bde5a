#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# seed_lcmlog.sh OUTDIR -- seed corpus of fuzz_lcmlog: small LCM logs with
# events on MSK_IMU (the harness's channel) and on another channel, their
# data the valid messages of seed_lcm.sh.
set -eu
out=${1:?usage: seed_lcmlog.sh OUTDIR}
here=$(cd "$(dirname "$0")" && pwd)
. "$here/../lcmlog.sh"
t=$(mktemp -d)
trap 'rm -rf "$t"' EXIT
sh "$here/seed_lcm.sh" "$t/m"
mkdir -p "$out"
event 0 MSK_IMU "$t/m/imu_1q" > "$out/log_1"
{ event 0 MSK_IMU "$t/m/imu_2r"; event 1 MSK_EXCITATION "$t/m/exc_3"; event 2 MSK_IMU "$t/m/imu_3q"; } > "$out/log_3"
: > "$t/empty"
{ event 0 OTHER "$t/empty"; event 1 MSK_IMU "$t/empty"; } > "$out/log_empty_data"
