# SPDX-License-Identifier: BSD-2-Clause
# osim_ik.py -- OpenSim 4 (PyPI's opensim wheel) on a marker IK problem, for
# tests/markerik/opensim.sh.  Writes only to stdout and the current folder
# (OpenSim's log file is switched off: a model loaded from a read-only
# reference folder leaves nothing there).
#
#   osim_ik.py markers MODEL.osim MOTION.mot STEP
#       OpenSim's model markers in ground [m] at every STEP-th pose of
#       MOTION (coordinates in degrees and m, as OpenSim's IK writes them):
#       TSV rows "row time marker x y z".
#   osim_ik.py ik MODEL.osim TRIAL.trc TASKS.xml T0 T1 ACCURACY OUT.mot
#       OpenSim's InverseKinematicsTool with the IKTaskSet of TASKS.xml
#       (an IKTaskSet or an InverseKinematicsTool set-up), constraint weight
#       Inf, the given accuracy, over T0..T1; OUT.mot in the current folder.
#   osim_ik.py cost MODEL.osim TRIAL.trc TASKS.xml MOTION.mot...
#       OpenSim's IK objective sum_k w_k |p_k(q) - x_k|^2 [m^2] (p_k from
#       OpenSim's kinematics, x_k from OpenSim's reading of the .trc, markers
#       missing in a frame skipped) at each pose of each MOTION: TSV rows
#       "time cost1 cost2 ...", the rows of the first MOTION.
import math
import sys

import opensim as osim

osim.Logger.removeFileSink()
osim.Logger.setLevelString("error")


def set_pose(model, state, labels, row):
    cs = model.getCoordinateSet()
    for j, name in enumerate(labels):
        if not cs.contains(name):
            continue
        c = cs.get(name)
        v = row[j]
        c.setValue(state, math.radians(v) if c.getMotionType() == 1 else v, False)
    model.realizePosition(state)


def task_set(path):
    text = open(path).read()
    if "<InverseKinematicsTool" in text:
        return osim.InverseKinematicsTool(path).getIKTaskSet()
    return osim.IKTaskSet(path)


def cmd_markers(path, mot, step):
    m = osim.Model(path)
    s = m.initSystem()
    t = osim.TimeSeriesTable(mot)
    labels = list(t.getColumnLabels())
    ms = m.getMarkerSet()
    times = t.getIndependentColumn()
    for r in range(0, t.getNumRows(), int(step)):
        set_pose(m, s, labels, t.getRowAtIndex(r))
        for i in range(ms.getSize()):
            p = ms.get(i).getLocationInGround(s)
            print("%d\t%.10g\t%s\t%.12g\t%.12g\t%.12g" % (r, times[r], ms.get(i).getName(), p.get(0), p.get(1), p.get(2)))


def cmd_ik(path, trc, tasks, t0, t1, acc, out):
    ik = osim.InverseKinematicsTool()
    m = osim.Model(path)
    ik.setModel(m)
    ik.set_IKTaskSet(task_set(tasks))
    ik.set_marker_file(trc)
    ik.set_constraint_weight(math.inf)
    ik.set_accuracy(float(acc))
    ik.setStartTime(float(t0))
    ik.setEndTime(float(t1))
    ik.set_results_directory(".")
    ik.set_report_errors(False)
    ik.set_output_motion_file(out)
    if not ik.run():
        sys.exit("OpenSim's InverseKinematicsTool failed")


def cmd_cost(path, trc, tasks, mots):
    m = osim.Model(path)
    s = m.initSystem()
    ms = m.getMarkerSet()
    ts = task_set(tasks)
    w = {}
    for i in range(ts.getSize()):
        k = ts.get(i)
        if k.getConcreteClassName() == "IKMarkerTask" and k.getApply():
            w[k.getName()] = k.getWeight()
    data = osim.TimeSeriesTableVec3(trc)
    units = data.getTableMetaDataAsString("Units") if data.hasTableMetaDataKey("Units") else "m"
    scale = {"mm": 1e-3, "cm": 1e-2, "m": 1.0}[units.strip()]
    dlabels = list(data.getColumnLabels())
    used = [(n, dlabels.index(n)) for n in w if ms.contains(n) and n in dlabels]
    dtimes = list(data.getIndependentColumn())
    tabs = [osim.TimeSeriesTable(p) for p in mots]
    for r in range(tabs[0].getNumRows()):
        t = tabs[0].getIndependentColumn()[r]
        f = min(range(len(dtimes)), key=lambda i: abs(dtimes[i] - t))
        xrow = data.getRowAtIndex(f)
        out = ["%.10g" % t]
        for tab in tabs:
            set_pose(m, s, list(tab.getColumnLabels()), tab.getRowAtIndex(r))
            c = 0.0
            for n, j in used:
                x = xrow[j]
                if math.isnan(x.get(0)):
                    continue
                p = ms.get(n).getLocationInGround(s)
                c += w[n] * sum((p.get(a) - scale * x.get(a)) ** 2 for a in range(3))
            out.append("%.10g" % c)
        print("\t".join(out))


cmd = sys.argv[1]
if cmd == "markers" and len(sys.argv) == 5:
    cmd_markers(*sys.argv[2:5])
elif cmd == "ik" and len(sys.argv) == 9:
    cmd_ik(*sys.argv[2:9])
elif cmd == "cost" and len(sys.argv) >= 6:
    cmd_cost(sys.argv[2], sys.argv[3], sys.argv[4], sys.argv[5:])
else:
    sys.exit("usage: osim_ik.py markers MODEL MOT STEP | ik MODEL TRC TASKS T0 T1 ACC OUT | cost MODEL TRC TASKS MOT...")
