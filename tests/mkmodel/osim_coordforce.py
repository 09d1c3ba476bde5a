# SPDX-License-Identifier: BSD-2-Clause
# osim_coordforce.py MODEL.osim Q:QDOT,... FORCE... -- the generalised force
# [N m] OpenSim computes for each ExpressionBasedCoordinateForce FORCE
# (calcExpressionForce) with its coordinate at each value Q [rad] and speed
# QDOT [rad/s].  TSV: force, q, qdot, force, and the coordinate's range
# (lo, hi) [rad] from the model.
import sys

import opensim as osim

path, states = sys.argv[1:3]
osim.Logger.setLevelString("error")
m = osim.Model(path)
s = m.initSystem()
print("# name\tq[rad]\tqdot[rad/s]\tforce[N*m]\tlo[rad]\thi[rad]")
for fname in sys.argv[3:]:
    f = osim.ExpressionBasedCoordinateForce.safeDownCast(m.getForceSet().get(fname))
    if f is None:
        sys.exit("%s: no ExpressionBasedCoordinateForce %s" % (path, fname))
    c = m.getCoordinateSet().get(f.get_coordinate())
    q0 = c.getValue(s)
    for st in states.split(","):
        q, qd = (float(x) for x in st.split(":"))
        c.setValue(s, q, False)
        c.setSpeedValue(s, qd)
        m.realizeVelocity(s)
        print("%s\t%.17g\t%.17g\t%.17g\t%.17g\t%.17g" % (fname, q, qd, f.calcExpressionForce(s), c.getRangeMin(), c.getRangeMax()))
    c.setValue(s, q0, False)
    c.setSpeedValue(s, 0)
