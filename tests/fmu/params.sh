# SPDX-License-Identifier: BSD-2-Clause
# The FMU's parameters against simulate's options on the same input
# (within the 1e-9 rad of simulate's printed digits): passive = false is
# -P, hip_flexion_r.start and knee_angle_r.start are -p, free_pelvis is -F,
# <coord>.locked is -K, the <coord>.torque inputs are simulate's
# <coord>.torque[N*m] input columns;
# a group input is the max rule: the group at 0.6 with one member's own
# input at 0.9 gives the run of per-muscle inputs max(own, group), bit for bit.
. "$TESTDIR/../lib.sh"
. "$TESTDIR/setup.inc"
fesgen -g hip-flexion_r -t 0.2 > exc.tsv || die "fesgen"
simulate -d 0.001 -P -s time,hip_flexion_r,knee_angle_r exc.tsv > nopas.tsv || die "simulate -P"
simulate -d 0.001 -p hip_flexion_r=20,knee_angle_r=45 -s time,hip_flexion_r,knee_angle_r exc.tsv > pose.tsv || die "simulate -p"
simulate -d 0.001 -F -s time,hip_flexion_r,knee_angle_r exc.tsv > free.tsv || die "simulate -F"
simulate -d 0.001 -p knee_angle_r=30,ankle_angle_r=10 -K knee_angle_r,ankle_angle_r -s time,hip_flexion_r,knee_angle_r exc.tsv > lock.tsv || die "simulate -K"
# joint torques: the hip-flexion run with 20 N m sin(2 pi 3 t) on the right
# knee and -15 N m on the left hip (extending it)
awk -F'\t' -v OFS='\t' '/^##/ { print; next } /^#/ { print $0, "knee_angle_r.torque[N*m]", "hip_flexion_l.torque[N*m]"; next }
	{ print $0, 20 * sin(6.283185307179586 * 3 * $1), -15 }' exc.tsv > exctau.tsv
simulate -d 0.001 -s time,hip_flexion_r,knee_angle_r,hip_flexion_l exctau.tsv > tau.tsv || die "simulate with torque columns"
[ "$(col tau.tsv hip_flexion_l | tail -1 | awk '{ print ($1 < -1) }')" = 1 ] || die "the left hip torque did not extend the hip: $(col tau.tsv hip_flexion_l | tail -1)"
"$PY" - <<'PY' || die "params"
import math, struct, sys
import fmutest as ft
names, rows = ft.read_tsv("exc.tsv")
d = math.pi / 180
cases = (("passive = false (-P)", "nopas.tsv", {}, {"passive": False}),
         ("hip 20 deg, knee 45 deg at the start (-p)", "pose.tsv", {"hip_flexion_r.start": 20 * d, "knee_angle_r.start": 45 * d}, {}),
         ("free pelvis (-F)", "free.tsv", {}, {"free_pelvis": True}),
         ("knee 30 deg and ankle 10 deg locked (-p, -K)", "lock.tsv", {"knee_angle_r.start": 30 * d, "ankle_angle_r.start": 10 * d},
          {"knee_angle_r.locked": True, "ankle_angle_r.locked": True}),
         ("joint torques on the right knee and the left hip (<coord>.torque columns)", "tau.tsv", {}, {}))
for label, ref, real, boolean in cases:
    names, rows = ft.read_tsv("exctau.tsv" if ref == "tau.tsv" else "exc.tsv")
    sn, sr = ft.read_tsv(ref)
    ih, ik = sn.index("hip_flexion_r"), sn.index("knee_angle_r")
    want = {round(r[0] / 0.001): r for r in sr}
    real = dict(real, step=0.001)
    i = ft.Inst(real=real, boolean=boolean)
    worst, n = 0.0, 0
    for t, x in ft.feed(i, names, rows, 0.001, 0.2):
        q = x.get(["hip_flexion_r", "knee_angle_r"])
        r = want[round(t / 0.001)]
        worst = max(worst, abs(q[0] - r[ih] * d), abs(q[1] - r[ik] * d))
        n += 1
    if ref == "lock.tsv" and abs(x.get(["knee_angle_r"])[0] - 30 * d) > 1e-12:
        sys.exit("FAIL: the locked knee moved")
    i.close()
    if n != 200 or not worst <= 1e-9:
        sys.exit("FAIL: %s: %d steps, FMU vs simulate %.3g rad" % (label, n, worst))
    print("ok - %s: FMU = simulate within %.2g rad over %d steps" % (label, worst, n))

# the max rule of group and muscle inputs
g = ft.Inst(name="group")
members = [n[:-len(".excitation")] for n in ("iliacus_r.excitation", "psoas_r.excitation") if n in g.vr]
if len(members) != 2:
    sys.exit("FAIL: iliacus_r, psoas_r not in the FMU")
g.set({"hip-flexion_r.excitation": 0.6, "iliacus_r.excitation": 0.9, "psoas_r.excitation": 0.2})
g.init_done()
p = ft.Inst(name="permuscle")
# the group's members, from the model description's own group input: the
# muscles whose activation moves when only the group is on
probe = ft.Inst(name="probe")
probe.set({"hip-flexion_r.excitation": 1.0})
probe.init_done()
probe.step(0.01)
mus = [n[:-len(".activation")] for n in probe.vr if n.endswith(".activation")]
act = dict(zip(mus, probe.get([m + ".activation" for m in mus])))
on = [m for m in mus if act[m] > 0.5]
probe.close()
if "iliacus_r" not in on or "psoas_r" not in on or len(on) > 10:
    sys.exit("FAIL: hip-flexion_r group drives %s" % on)
u = {m + ".excitation": 0.6 for m in on}
u["iliacus_r.excitation"] = 0.9
p.set(u)
p.init_done()
outs = [n for n, v in g.var.items() if v.causality == "output"]
for k in range(100):
    g.step(0.001); p.step(0.001)
a, b = g.get(outs), p.get(outs)
if struct.pack("%dd" % len(a), *a) != struct.pack("%dd" % len(b), *b):
    sys.exit("FAIL: group input + own inputs differ from per-muscle max(own, group)")
ia = g.get(["iliacus_r.activation", "psoas_r.activation"])
print("ok - group 0.6 with iliacus_r's own 0.9 and psoas_r's own 0.2 = per-muscle max inputs, bit for bit over 0.1 s (activations %.3f, %.3f; group: %s)" % (ia[0], ia[1], ",".join(on)))
g.close(); p.close()
PY
pass "parameters = simulate's options; the max rule of group inputs"
