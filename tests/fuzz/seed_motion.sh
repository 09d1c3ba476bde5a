#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# seed_motion.sh [OUTDIR] -- seed corpus for fuzz_motion: kinematics tables as
# msk and OpenSim 3/4 write them, and foot-force tables, built here.
set -eu
d=${1:-seeds}   # (tests/run.sh runs it without OUTDIR: it then writes ./seeds)
mkdir -p "$d"
awk 'BEGIN { print "# time[s]\thip_flexion_r[deg]\tpelvis_tx[m]\thip_flexion_r.speed[deg/s]"; for (k = 0; k < 12; k++) printf "%g\t%g\t%g\t%g\n", k / 60, 10 * sin(k / 5), 0.01 * k, 2 * cos(k / 5) }' > "$d/tsv"
awk 'BEGIN { print "Coordinates\nversion=1\nnRows=12\nnColumns=3\ninDegrees=yes\nendheader\ntime\thip_flexion_r\tpelvis_tx"; for (k = 0; k < 12; k++) printf "%g\t%g\t%g\n", k / 60, 10 * sin(k / 5), 0.01 * k }' > "$d/mot"
awk 'BEGIN { print "states\nversion=1\nnRows=8\nnColumns=4\ninDegrees=no\nendheader\ntime\t/jointset/hip_r/hip_flexion_r/value\t/jointset/hip_r/hip_flexion_r/speed\t/forceset/soleus_r/activation"; for (k = 0; k < 8; k++) printf "%g\t%g\t%g\t%g\n", k / 100, 0.1 * k, 0.1, 0.05 * k }' > "$d/sto"
awk 'BEGIN { print "# time[s]\tground_force_vx[N]\tground_force_vy[N]\tground_force_vz[N]\tground_force_px[m]\tground_force_py[m]\tground_force_pz[m]\tground_torque_x[N*m]\tground_torque_y[N*m]\tground_torque_z[N*m]"; for (k = 0; k < 10; k++) printf "%g\t1\t%g\t0\t0.1\t0\t0\t0\t0.5\t0\n", k / 100, 100 * k }' > "$d/grf"
printf '# time[s]\thip_flexion_r[deg]\n0\tNaN\n' > "$d/nan"
