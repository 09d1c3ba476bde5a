#!/usr/bin/env python3
"""fmu_pd.py -- a co-simulation loop over msk's FMU (make fmu) in FMPy:
a PD controller at 100 Hz commands the right knee's external torque and
holds the knee at 30 deg of flexion with every muscle (the quadriceps
included) at zero excitation.

  python3 examples/fmu_pd.py [build/fmu/msk.fmu] [seconds]

Prints time, knee angle (deg) and torque (N m) every 0.1 s and, at the end,
the largest error over the last second; exit 0 when it is within 1 deg.
Needs the FMU's knee_angle_r.torque input (the external joint torques)."""
import math
import sys

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

fmu = sys.argv[1] if len(sys.argv) > 1 else "build/fmu/msk.fmu"
tend = float(sys.argv[2]) if len(sys.argv) > 2 else 3.0
md = read_model_description(fmu)
vr = {v.name: v.valueReference for v in md.modelVariables}
if "knee_angle_r.torque" not in vr:
    sys.exit("fmu_pd.py: %s has no input knee_angle_r.torque (external joint torques)" % fmu)

f = FMU2Slave(guid=md.guid, unzipDirectory=extract(fmu), modelIdentifier="msk", instanceName="pd")
f.instantiate()
f.setupExperiment(startTime=0)
f.enterInitializationMode()
f.setReal([vr["step"]], [0.001])
f.exitInitializationMode()

ref = 30 * math.pi / 180
kp, kd = 200.0, 15.0            # N m/rad, N m s/rad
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
        print("%.2f\t%.4f\t%.3f" % (t, q * 180 / math.pi, tau))
    if t > tend - 1.0:
        worst = max(worst, abs(q - ref) * 180 / math.pi)
f.terminate()
f.freeInstance()
print("## largest knee error over the last second: %.4f deg" % worst)
sys.exit(0 if worst <= 1.0 else 1)
