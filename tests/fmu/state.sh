# SPDX-License-Identifier: BSD-2-Clause
# FMU state: saved at 0.5 s, run on to 1 s, restored, run again: every
# output bit for bit the same (excitations and a knee torque as inputs; the
# inputs are part of the state) (in memory and through serialise /
# deserialise into a second instance), in both modes; two instances with
# different parameters in one process stay independent.
. "$TESTDIR/../lib.sh"
. "$TESTDIR/setup.inc"
fesgen -g hip-flexion_r -t 1 > exc.tsv || die "fesgen"
"$PY" - <<'PY' || die "state"
import math, struct, sys
import fmutest as ft
names, rows = ft.read_tsv("exc.tsv")
for fast, h in ((False, 0.001), (True, 0.004)):
    mode = "fast" if fast else "default"
    a = ft.Inst(real={"step": h}, boolean={"fast": fast})
    outs = [n for n, v in a.var.items() if v.causality == "output"]
    run, ins, saved, blob, tau = [], [], None, None, 0.0
    for t, i in ft.feed(a, names, rows, h, 1.0):
        # the knee torque this step ran with; the next one's (an input held
        # in the state: the saved value must come back)
        ins.append(dict(i.last_u, **{"knee_angle_r.torque": tau}))
        run.append(i.get(outs))
        tau = 8 * math.sin(2 * math.pi * 2 * t)
        i.set({"knee_angle_r.torque": tau})
        if saved is None and t >= 0.5 - 1e-12:
            saved = i.f.getFMUstate()
            blob = i.f.serializeFMUstate(saved)
            t_saved, k_saved, tau_saved = t, len(run) - 1, tau
    if saved is None:
        sys.exit("FAIL: no state saved")
    # restore, replay the same inputs after 0.5 s
    a.f.setFMUstate(saved)
    a.t = t_saved
    replay = []
    for u in ins[k_saved + 1:]:
        a.set(u)
        a.step(h)
        replay.append(a.get(outs))
    want = run[k_saved + 1:]
    bits = lambda v: struct.pack("%dd" % len(v), *v)
    if len(replay) != len(want) or any(bits(x) != bits(y) for x, y in zip(replay, want)):
        bad = next(k for k, (x, y) in enumerate(zip(replay, want)) if bits(x) != bits(y))
        d = max(abs(p - q) for p, q in zip(replay[bad], want[bad]))
        sys.exit("FAIL: %s: restored run differs from step %d on (%.3g)" % (mode, bad, d))
    print("ok - %s mode: restored at %.3f s, %d steps x %d outputs bit for bit the same" % (mode, t_saved, len(want), len(outs)))
    # serialised state into a fresh instance: the same outputs at the saved time and after
    c = ft.Inst(real={"step": h}, boolean={"fast": fast})
    c.init_done()
    st = c.f.deSerializeFMUstate(blob)
    c.f.setFMUstate(st)
    c.t = t_saved
    if bits(c.get(outs)) != bits(run[k_saved]):
        sys.exit("FAIL: %s: deserialised state's outputs differ" % mode)
    if c.get(["knee_angle_r.torque"])[0] != tau_saved or tau_saved == 0:
        sys.exit("FAIL: %s: deserialised state's knee torque input %r, saved %r" % (mode, c.get(["knee_angle_r.torque"])[0], tau_saved))
    for k, u in enumerate(ins[k_saved + 1:k_saved + 51]):
        c.set(u)
        c.step(h)
        if bits(c.get(outs)) != bits(run[k_saved + 1 + k]):
            sys.exit("FAIL: %s: deserialised state: step %d after it differs" % (mode, k))
    print("ok - %s mode: serialised state (%d bytes) deserialised into another instance: outputs and 50 steps on bit for bit" % (mode, len(blob)))
    c.f.freeFMUstate(st)
    c.close()
    a.f.freeFMUstate(saved)
    a.close()

# two instances, different parameters, stepped in turn
exc = {"hip-flexion_r.excitation": 0.6}
p = ft.Inst(name="p", real={"step": 0.001})
q = ft.Inst(name="q", real={"step": 0.002, "iliacus_r.F0_scale": 0.2, "psoas_r.F0_scale": 0.2, "recfem_r.F0_scale": 0.2})
solo = ft.Inst(name="solo", real={"step": 0.001})
for i in (p, q, solo):
    i.set(exc)
    i.init_done()
for k in range(250):
    p.step(0.002); q.step(0.002)
for k in range(250):
    solo.step(0.002)
hp, hq, hs = p.get(["hip_flexion_r"])[0], q.get(["hip_flexion_r"])[0], solo.get(["hip_flexion_r"])[0]
if hp != hs:
    sys.exit("FAIL: instance p beside q: %r, alone %r" % (hp, hs))
if not hq < hp - 0.05:
    sys.exit("FAIL: hip flexors at 20 %% F0 flex the hip %.4f rad, full ones %.4f" % (hq, hp))
print("ok - two instances: p beside q bit for bit p alone (%.6f rad); q with weak flexors %.6f rad" % (hp, hq))
for i in (p, q, solo):
    i.close()
PY
pass "state save/restore bit for bit; independent instances"
