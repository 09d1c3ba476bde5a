#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-2-Clause
"""fmu_pd.py -- a co-simulation loop over msk's FMU (make fmu) in FMPy:
a PD controller at 100 Hz commands the right knee's external torque
(knee_angle_r.torque) and holds the knee at 30 deg of flexion with every
muscle (the quadriceps included) at zero excitation.  Every other
coordinate is locked (<coord>.locked): the shank and foot hang from the
knee of a fixed pelvis and thigh, and the knee starts at 60 deg.

  python3 examples/fmu_pd.py [build/fmu/msk.fmu] [seconds] [kp] [kd]

Prints time, knee angle (deg) and torque (N m) every 0.1 s and, at the end,
the largest error over the last second; exit 0 when it is within 1 deg.
The error that remains is the PD law's own: the torque that holds the
shank against gravity, the knee's passive moment and the muscles' passive
forces (about 8 N m at 30 deg) is kp times the error."""
import math
import sys

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

fmu = sys.argv[1] if len(sys.argv) > 1 else "build/fmu/msk.fmu"
tend = float(sys.argv[2]) if len(sys.argv) > 2 else 3.0
kp = float(sys.argv[3]) if len(sys.argv) > 3 else 800.0   # N m/rad
kd = float(sys.argv[4]) if len(sys.argv) > 4 else 35.0    # N m s/rad
md = read_model_description(fmu)
vr = {v.name: v.valueReference for v in md.modelVariables}
if "knee_angle_r.torque" not in vr:
    sys.exit("fmu_pd.py: %s has no input knee_angle_r.torque (external joint torques)" % fmu)

f = FMU2Slave(guid=md.guid, unzipDirectory=extract(fmu), modelIdentifier="msk", instanceName="pd")
f.instantiate()
f.setupExperiment(startTime=0)
f.enterInitializationMode()
f.setReal([vr["step"], vr["knee_angle_r.start"]], [0.001, math.radians(60)])
locks = [v for n, v in vr.items() if n.endswith(".locked") and n != "knee_angle_r.locked"]
f.setBoolean(locks, [True] * len(locks))
f.exitInitializationMode()

ref = math.radians(30)
dt, t, worst = 0.01, 0.0, 0.0   # 100 Hz
q, qd = f.getReal([vr["knee_angle_r"], vr["knee_angle_r.speed"]])
n = int(round(tend / dt))
for k in range(n):
    tau = kp * (ref - q) - kd * qd
    f.setReal([vr["knee_angle_r.torque"]], [tau])
    f.doStep(currentCommunicationPoint=t, communicationStepSize=dt)
    t += dt
    q, qd = f.getReal([vr["knee_angle_r"], vr["knee_angle_r.speed"]])
    if k % 10 == 9:
        print("%.2f\t%.4f\t%.3f" % (t, math.degrees(q), tau))
    if t > tend - 1.0:
        worst = max(worst, abs(math.degrees(q - ref)))
f.terminate()
f.freeInstance()
print("## largest knee error over the last second: %.4f deg" % worst)
sys.exit(0 if worst <= 1.0 else 1)
