# SPDX-License-Identifier: BSD-2-Clause
# Bad input to the FMU: an FMI error status and a logged message, never a
# crash; the instance stays usable where the standard allows.
. "$TESTDIR/../lib.sh"
. "$TESTDIR/setup.inc"
"$PY" - <<'PY' || die "errors"
import math, sys
import fmutest as ft
a = ft.Inst()
vr = a.vr["bflh_r.excitation"]
ft.expect_error(a, "excitation 1.5", lambda: a.f.setReal([vr], [1.5]), "an excitation is in [0, 1]")
ft.expect_error(a, "excitation -0.1", lambda: a.f.setReal([vr], [-0.1]), "an excitation is in [0, 1]")
ft.expect_error(a, "excitation NaN", lambda: a.f.setReal([vr], [math.nan]), "not a number")
ft.expect_error(a, "group excitation 2", lambda: a.set({"hip-flexion_r.excitation": 2}), "an excitation is in [0, 1]")
ft.expect_error(a, "unknown Real vr", lambda: a.f.getReal([999999]), "unknown value reference 999999")
ft.expect_error(a, "unknown Real vr set", lambda: a.f.setReal([999999], [0.0]), "unknown value reference 999999")
ft.expect_error(a, "unknown Boolean vr", lambda: a.f.getBoolean([77]), "unknown value reference 77")
ft.expect_error(a, "Integer vr", lambda: a.f.getInteger([0]), "unknown value reference 0")
ft.expect_error(a, "step 0", lambda: a.set({"step": 0}), "must be in (0, 0.1]")
ft.expect_error(a, "set an output", lambda: a.set({"hip_flexion_r": 0.1}), "is an output")
ft.expect_error(a, "F0 scale 0", lambda: a.set({"bflh_r.F0_scale": 0.0}), "must be >= 1e-9")
ft.expect_error(a, "torque NaN", lambda: a.set({"knee_angle_r.torque": math.nan}), "not a number")
ft.expect_error(a, "torque inf", lambda: a.set({"knee_angle_r.torque": math.inf}), "not a number")
ft.expect_error(a, "floor slope 2 rad", lambda: a.set({"floor_rz": 2.0}), "a floor slope is within")
ft.expect_error(a, "floor height 1e9", lambda: a.set({"floor_height": 1e9}), "beyond")
a.init_done()
ft.expect_error(a, "communication step 0.0015 at step 0.001", lambda: a.step(0.0015), "is not a multiple of the step 0.001")
ft.expect_error(a, "communication step -1", lambda: a.step(-1), "must be > 0")
ft.expect_error(a, "parameter after initialisation", lambda: a.set({"step": 0.002}), "a parameter is set before")
ft.expect_error(a, "wrong communication point", lambda: a.f.doStep(currentCommunicationPoint=0.5, communicationStepSize=0.001), "is not the FMU's time")
ft.expect_error(a, "truncated serialised state", lambda: a.f.deSerializeFMUstate(b"\0" * 10), "truncated")
# a rejected call changed nothing: the instance still steps and the value is the old one
if a.get(["bflh_r.excitation"])[0] != 0:
    sys.exit("FAIL: a rejected excitation was stored")
a.step(0.01)
print("ok - after the errors the instance steps on (t = %.3f s)" % a.t)
# a mismatching state: a fast-mode state into a default-mode instance
f = ft.Inst(boolean={"fast": True}, real={"step": 0.004})
f.init_done()
s = f.f.getFMUstate()
blob = f.f.serializeFMUstate(s)
st = a.f.deSerializeFMUstate(blob)
ft.expect_error(a, "state of the fast mode into the default mode", lambda: a.f.setFMUstate(st), "state of another model or mode")
a.close(); f.close()
# a torque on a coordinate locked by a parameter: fmi2DoStep refuses it, names it, and steps on without it
k = ft.Inst(boolean={"knee_angle_r.locked": True})
k.init_done()
k.set({"knee_angle_r.torque": 5.0})
ft.expect_error(k, "torque on a locked knee", lambda: k.step(0.01), "knee_angle_r cannot take a joint torque (locked or welded)")
k.set({"knee_angle_r.torque": 0.0})
k.step(0.01)
print("ok - with the torque off the instance steps on (t = %.3f s)" % k.t)
k.close()
PY
pass "bad inputs -> fmi2Error with a logged message"
