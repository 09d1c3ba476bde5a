# SPDX-License-Identifier: BSD-2-Clause
# osim_force.py MODEL.osim COORD LO:HI:STEP MUSCLES ACT,... [C=V,...] -- the
# tendon force [N] of each muscle in static fibre-tendon equilibrium
# (Model::equilibrateMuscles at fibre velocity 0) computed by OpenSim itself
# with the muscle's own class, at each activation ACT (every muscle), COORD
# swept LO..HI degrees, the other coordinates at their defaults or at the
# given values (degrees).  TSV: act, COORD[deg], then MUSCLE[N] per muscle.
import math
import sys

import opensim as osim

path, cname, rng, muscles, act = sys.argv[1:6]
pose = sys.argv[6] if len(sys.argv) > 6 else ""
acts = [float(x) for x in act.split(",")]
osim.Logger.setLevelString("error")
m = osim.Model(path)
s = m.initSystem()
cs = m.getCoordinateSet()
for kv in filter(None, pose.split(",")):
    k, v = kv.split("=")
    c = cs.get(k)
    c.setValue(s, math.radians(float(v)) if c.getMotionType() == 1 else float(v))
names = muscles.split(",")
mus = [m.getMuscles().get(n) for n in names]
lo, hi, step = (float(x) for x in rng.split(":"))
c = cs.get(cname)
print("## classes\t%s" % " ".join(u.getConcreteClassName() for u in mus))
print("# act\t%s[deg]\t%s" % (cname, "\t".join("%s[N]" % n for n in names)))
for act in acts:
    for i in range(int(round((hi - lo) / step)) + 1):
        a = lo + i * step
        c.setValue(s, math.radians(a))
        for u in mus:
            u.setActivation(s, act)
        m.equilibrateMuscles(s)
        m.realizeDynamics(s)
        print("%g\t%g\t%s" % (act, a, "\t".join("%.10g" % u.getTendonForce(s) for u in mus)))
