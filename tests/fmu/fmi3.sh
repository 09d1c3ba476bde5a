# SPDX-License-Identifier: BSD-2-Clause
# The FMI 3.0 variant (build/fmu/msk3.fmu, fmu/fmu3.c over the FMI 2.0
# functions in the same msk.so): FMPy's validation; the Fig. 15 run with a
# knee torque and a lock through FMI 3.0 bit for bit FMI 2.0's (the same
# simulation) and the independent variable time = the communication point;
# state save / restore / serialise bit for bit; a bad input and a
# communication step that is not a multiple of the step: fmi3Error with the
# message through fmi3LogMessageCallback.
. "$TESTDIR/../lib.sh"
. "$TESTDIR/setup.inc"
MSK_FMU3=${MSK_FMU3:-$(dirname "$MSK_FMU")/msk3.fmu}; export MSK_FMU3
[ -f "$MSK_FMU3" ] || skip "no $MSK_FMU3 (make fmu)"
fesgen -g hip-flexion_r -t 1 > exc.tsv || die "fesgen"
"$PY" - <<'PY' || die "fmi3"
import math, os, struct, sys
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi3 import FMU3Slave
from fmpy.validation import validate_fmu
import fmutest as ft
path = os.environ["MSK_FMU3"]
problems = validate_fmu(path)
if problems:
    sys.exit("FAIL: fmpy validate: " + "; ".join(map(str, problems)))
md = read_model_description(path)
if md.fmiVersion != "3.0" or not md.coSimulation.canGetAndSetFMUstate or not md.coSimulation.canSerializeFMUstate:
    sys.exit("FAIL: FMI version %s / flags" % md.fmiVersion)
vr = {v.name: v.valueReference for v in md.modelVariables}
var = {v.name: v for v in md.modelVariables}
if len(set(vr.values())) != len(vr) or var["time"].causality != "independent":
    sys.exit("FAIL: value references not unique, or no independent time")
m2 = ft.md()
if len(md.modelVariables) != len(m2.modelVariables) + 1:
    sys.exit("FAIL: %d FMI 3.0 variables, FMI 2.0 has %d (+ time)" % (len(md.modelVariables), len(m2.modelVariables)))
print("ok - fmpy validate (FMI 3.0): no problems; %d variables with unique value references, time independent" % len(md.modelVariables))
d = extract(path)
logs = []
def log(env, status, cat, msg):
    logs.append((status, msg.decode()))
n3 = [0]
def inst(real=None, boolean=None):
    n3[0] += 1
    f = FMU3Slave(guid=md.guid, unzipDirectory=d, modelIdentifier="msk", instanceName="m3_%d" % n3[0])
    f.instantiate(logMessage=log)
    f.enterInitializationMode(startTime=0.0)
    if real:
        f.setFloat64([vr[k] for k in real], list(real.values()))
    if boolean:
        f.setBoolean([vr[k] for k in boolean], list(boolean.values()))
    return f

names, rows = ft.read_tsv("exc.tsv")
mus = [(i, n) for i, n in enumerate(names) if n.endswith(".excitation")]
h = 0.001
D = math.pi / 180
outs = [n for n in vr if var[n].causality == "output"]
real = {"step": h, "knee_angle_r.start": 30 * D, "ankle_angle_l.start": 5 * D}
f3 = inst(real, {"ankle_angle_l.locked": True})
f2 = ft.Inst(real=real, boolean={"ankle_angle_l.locked": True})
f3.setFloat64([vr[n] for _, n in mus], [rows[0][i] for i, _ in mus])
f3.exitInitializationMode()
bits = lambda v: struct.pack("%dd" % len(v), *v)
t, k, r0, r1, worst, saved = 0.0, 0, rows[0], rows[0], 0, None
for step, x in ft.feed(f2, names, rows, h, 1.0):
    u = [x.last_u[n] for _, n in mus]
    tau = 10 * math.sin(2 * math.pi * t)
    f3.setFloat64([vr[n] for _, n in mus] + [vr["knee_angle_r.torque"]], u + [tau])
    ev, term, early, last = f3.doStep(currentCommunicationPoint=t, communicationStepSize=h)
    t += h
    o3, o2 = f3.getFloat64([vr[n] for n in outs]), x.get(outs)
    if bits(o3) != bits(o2) or term or ev or abs(last - t) > 1e-12 or f3.getFloat64([vr["time"]])[0] != last:
        sys.exit("FAIL: FMI 3.0 vs 2.0 at t = %.3f (terminate %s, last %r)" % (t, term, last))
    if k == 499:
        saved, blob, t_saved, o_saved = f3.getFMUState(), None, t, o3
        blob = f3.serializeFMUState(saved)
        ins = []
    if saved is not None and k >= 500:
        ins.append((u, tau, o3))
    # the next step's knee torque in the FMI 2.0 instance too
    x.set({"knee_angle_r.torque": 10 * math.sin(2 * math.pi * t)})
    k += 1
q = f3.getFloat64([vr["knee_angle_l"], vr["ankle_angle_l"]])
if k != 1000 or abs(q[1] - 5 * D) > 1e-12:
    sys.exit("FAIL: %d steps, locked ankle at %r" % (k, q[1]))
print("ok - Fig. 15 with a knee torque and a locked ankle: FMI 3.0 = FMI 2.0 bit for bit, %d steps x %d outputs; time = the communication point" % (k, len(outs)))
# restore and replay
f3.setFMUState(saved)
if bits(f3.getFloat64([vr[n] for n in outs])) != bits(o_saved):
    sys.exit("FAIL: outputs right after the restore differ")
t = t_saved
for u, tau, o in ins:
    f3.setFloat64([vr[n] for _, n in mus] + [vr["knee_angle_r.torque"]], u + [tau])
    f3.doStep(currentCommunicationPoint=t, communicationStepSize=h)
    t += h
    if bits(f3.getFloat64([vr[n] for n in outs])) != bits(o):
        sys.exit("FAIL: FMI 3.0 restored run differs at t = %.3f" % t)
g = inst(real, {"ankle_angle_l.locked": True})
g.exitInitializationMode()
s2 = g.deserializeFMUState(blob)
g.setFMUState(s2)
if bits(g.getFloat64([vr[n] for n in outs])) != bits(o_saved) or g.getFloat64([vr["time"]])[0] != t_saved:
    sys.exit("FAIL: the deserialised FMI 3.0 state differs")
print("ok - FMI 3.0 state: restored at %.3f s, %d steps bit for bit; serialised (%d bytes) into another instance" % (t_saved, len(ins), len(blob)))
# errors through the logger
def expect(what, fn, pattern):
    n0 = len(logs)
    try:
        fn()
    except FMICallException:
        msgs = [m for st, m in logs[n0:] if st == 3]
        if not any(pattern in m for m in msgs):
            sys.exit("FAIL: %s: logged %r, want %r" % (what, logs[n0:], pattern))
        print("ok - FMI 3.0 %s -> fmi3Error, logged '%s'" % (what, msgs[-1]))
        return
    sys.exit("FAIL: %s: no error" % what)
expect("excitation 1.5", lambda: g.setFloat64([vr["bflh_r.excitation"]], [1.5]), "fmi3SetFloat64: bflh_r.excitation = 1.5: an excitation is in [0, 1]")
expect("communication step 0.0015", lambda: g.doStep(currentCommunicationPoint=t_saved, communicationStepSize=0.0015), "fmi3DoStep: communication step 0.0015 s is not a multiple of the step 0.001")
expect("set time", lambda: g.setFloat64([vr["time"]], [1.0]), "independent variable")
expect("an Int32 value reference", lambda: g.getInt32([vr["step"]]), "no variables of this type")
expect("event mode", lambda: g.enterEventMode(), "event mode is not supported")
g.doStep(currentCommunicationPoint=t_saved, communicationStepSize=0.01)
print("ok - after the errors the instance steps on")
for x in (f3, g):
    x.terminate(); x.freeInstance()
f2.close()
PY
pass "FMI 3.0: validation, = FMI 2.0 bit for bit, state, errors"
