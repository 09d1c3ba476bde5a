# SPDX-License-Identifier: BSD-2-Clause
# osim_contact.py MODEL.osim -- per SmoothSphereHalfSpaceForce of MODEL.osim,
# computed by OpenSim itself at the default state: the sphere's name, its
# radius, its centre's height above ground (m) and the force on it in ground
# (N, x y z), TSV on stdout.
import sys

import opensim as osim

osim.Logger.setLevelString("error")
m = osim.Model(sys.argv[1])
s = m.initSystem()
m.realizeDynamics(s)
fs = m.getForceSet()
print("# force\tsphere\tradius[m]\ty[m]\tfx[N]\tfy[N]\tfz[N]")
for i in range(fs.getSize()):
    f = fs.get(i)
    if f.getConcreteClassName() != "SmoothSphereHalfSpaceForce":
        continue
    v = f.getRecordValues(s)
    name = f.getSocket("sphere").getConnecteePath().split("/")[-1]
    sp = osim.ContactSphere.safeDownCast(m.getContactGeometrySet().get(name))
    p = sp.getFrame().findStationLocationInGround(s, sp.get_location())
    print("%s\t%s\t%.10g\t%.10g\t%.10g\t%.10g\t%.10g" % (f.getName(), sp.getName(), sp.getRadius(), p[1], v.get(0), v.get(1), v.get(2)))
