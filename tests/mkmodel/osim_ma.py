# SPDX-License-Identifier: BSD-2-Clause
# osim_ma.py MODEL.osim COORD LO:HI:STEP MUSCLES [C=V,...] -- moment arms [cm]
# computed by OpenSim itself (Muscle::computeMomentArm) on MODEL.osim: COORD
# swept LO..HI degrees, the other coordinates at their defaults or at the
# given values (degrees), coupled coordinates following through OpenSim's
# constraints.  TSV with momentarm(1)'s header form on stdout; the first
# comment line has the model's counts (bodies joints coordinates muscles
# forces markers contact-geometry) for the test to compare.
import math
import sys

import opensim as osim

path, cname, rng, muscles = sys.argv[1:5]
pose = sys.argv[5] if len(sys.argv) > 5 else ""
osim.Logger.setLevelString("error")
m = osim.Model(path)
s = m.initSystem()
cs = m.getCoordinateSet()
print("## counts\t%d %d %d %d %d %d %d" % (m.getBodySet().getSize(), m.getJointSet().getSize(),
      cs.getSize(), m.getMuscles().getSize(), m.getForceSet().getSize(), m.getMarkerSet().getSize(),
      m.getContactGeometrySet().getSize()))
for kv in filter(None, pose.split(",")):
    k, v = kv.split("=")
    c = cs.get(k)
    v = float(v)
    c.setValue(s, math.radians(v) if c.getMotionType() == 1 else v)
lo, hi, step = (float(x) for x in rng.split(":"))
c = cs.get(cname)
mus = [m.getMuscles().get(n) for n in muscles.split(",")]
print("# %s[deg]\t%s" % (cname, "\t".join("%s[cm]" % n for n in muscles.split(","))))
n = int(round((hi - lo) / step))
for i in range(n + 1):
    a = lo + i * step
    c.setValue(s, math.radians(a))
    m.realizePosition(s)
    print("%g\t%s" % (a, "\t".join("%.10g" % (100 * u.computeMomentArm(s, c)) for u in mus)))
