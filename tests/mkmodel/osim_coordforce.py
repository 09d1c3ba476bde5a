# SPDX-License-Identifier: BSD-2-Clause
# osim_coordforce.py MODEL.osim FORCE COORD Q:QDOT,... -- the generalised
# force [N m] OpenSim computes for the ExpressionBasedCoordinateForce FORCE
# (calcExpressionForce) with coordinate COORD at each value Q [rad] and
# speed QDOT [rad/s].  TSV: q, qdot, force, and the coordinate's range
# (lo, hi) [rad] from the model.
import sys

import opensim as osim

path, fname, cname, states = sys.argv[1:5]
osim.Logger.setLevelString("error")
m = osim.Model(path)
s = m.initSystem()
c = m.getCoordinateSet().get(cname)
f = osim.ExpressionBasedCoordinateForce.safeDownCast(m.getForceSet().get(fname))
if f is None:
    sys.exit("%s: no ExpressionBasedCoordinateForce %s" % (path, fname))
print("# q[rad]\tqdot[rad/s]\tforce[N*m]\tlo[rad]\thi[rad]")
for st in states.split(","):
    q, qd = (float(x) for x in st.split(":"))
    c.setValue(s, q, False)
    c.setSpeedValue(s, qd)
    m.realizeVelocity(s)
    print("%.17g\t%.17g\t%.17g\t%.17g\t%.17g" % (q, qd, f.calcExpressionForce(s), c.getRangeMin(), c.getRangeMax()))
