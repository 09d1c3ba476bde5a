# SPDX-License-Identifier: BSD-2-Clause
# osim_place.py MODEL.osim STATIC.trc T0 T1 TASKS.xml ACCURACY -- OpenSim's
# MarkerPlacer (OpenSim 4.6, PyPI's opensim wheel) step by step, with the
# accuracy of its static IK as an argument (MarkerPlacer itself leaves the
# Assembler's default, 1e-4): the static trial averaged over T0..T1
# (MarkerData::averageFrames), one InverseKinematicsSolver assemble with the
# IKTaskSet of TASKS.xml (marker tasks; coordinate tasks at their manual
# value or the model's default, constraint weight Inf), then every marker
# that is not fixed moved onto its measured place in its body.  Prints
# "marker body x y z" [m, body frame] for every model marker on stdout;
# writes nothing else (OpenSim's log file is switched off).
import math
import sys

import opensim as osim

osim.Logger.removeFileSink()
osim.Logger.setLevelString("error")
path, trc, t0, t1, tasks, acc = sys.argv[1:7]
md = osim.MarkerData(trc)
md.averageFrames(-1, float(t0), float(t1))
md.convertToUnits(osim.Units("m"))
names = [md.getMarkerNames().get(i) for i in range(md.getNumMarkers())]
frame = md.getFrame(0)
m = osim.Model(path)
s = m.initSystem()
cs = m.getCoordinateSet()
ms = m.getMarkerSet()
ts = osim.IKTaskSet(tasks)
weights = osim.SetMarkerWeights()
crefs = osim.SimTKArrayCoordinateReference()
for i in range(ts.getSize()):
    t = ts.get(i)
    if not t.getApply():
        continue
    if t.getConcreteClassName() == "IKMarkerTask":
        if t.getName() in names and ms.contains(t.getName()):
            weights.cloneAndAppend(osim.MarkerWeight(t.getName(), t.getWeight()))
    else:
        ct = osim.IKCoordinateTask.safeDownCast(t)
        v = ct.getValue() if ct.getValueType() == 1 else cs.get(t.getName()).getValue(s)
        r = osim.CoordinateReference(t.getName(), osim.Constant(v))
        r.setWeight(t.getWeight())
        crefs.push_back(r)
table = osim.TimeSeriesTableVec3()
table.setColumnLabels(names)
row = osim.RowVectorVec3(len(names))
for i in range(len(names)):
    p = frame.getMarker(i)
    row[i] = osim.Vec3(p.get(0), p.get(1), p.get(2))
table.appendRow(0.0, row)
ik = osim.InverseKinematicsSolver(m, osim.MarkersReference(table, weights), crefs, math.inf)
ik.setAccuracy(float(acc))
s.setTime(0)
ik.assemble(s)
m.realizePosition(s)
for i in range(ms.getSize()):
    mk = ms.get(i)
    loc = mk.get_location()
    if mk.getName() in names and not mk.get_fixed():
        p = frame.getMarker(names.index(mk.getName()))
        if not math.isnan(p.get(0)):
            loc = m.getGround().findStationLocationInAnotherFrame(s, osim.Vec3(p.get(0), p.get(1), p.get(2)), mk.getParentFrame())
    body = mk.getParentFrameName().split("/")[-1]
    print("%s\t%s\t%.12g\t%.12g\t%.12g" % (mk.getName(), body, loc.get(0), loc.get(1), loc.get(2)))
