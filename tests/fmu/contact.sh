# SPDX-License-Identifier: BSD-2-Clause
# Ground contact through the FMU (contact, floor_height, floor_rz with the
# free pelvis): the feet's ground reactions, centres of pressure and free
# moments as outputs, the same as simulate -G's OpenSim columns (r_ground_*,
# l_ground_*) every step for the same scene and set-up, the body's weight
# carried; and the FMU state with the feet on the ground: saved, run on,
# restored, run again, every output (the ground reactions too, right after
# the restore) bit for bit, also through serialise / deserialise.
. "$TESTDIR/../lib.sh"
. "$TESTDIR/setup.inc"
contact_setup 3
printf "$hdr"'floor\t0\t%s\t0\t-\t-\t-\t0\t0\n' "$floor" > level.tsv
printf "$hdr"'floor\t0\t%s\t0\t-\t-\t-\t4\t0\n' "$(awk -v l="$low" 'BEGIN { printf "%.10g", l - 0.005 }')" > slope.tsv
simulate -z -F -p $pose -K "$lock" -G level.tsv -t 2 -d 0.001 -s time,r_ground,l_ground zero.tsv > level_sim.tsv || die "simulate level"
simulate -z -F -p $pose -K "$lock" -G slope.tsv -t 0.3 -d 0.001 -s time,r_ground,l_ground zero.tsv > slope_sim.tsv || die "simulate slope"
W=$(mkmodel -s default | awk -F'\t' '$1 == "## total_mass[kg]" { print $2 * 9.80665 }')
[ -n "$W" ] || die "no total mass from mkmodel -s"
FLOOR=$floor LOW=$low W=$W "$PY" - <<'PY' || die "contact"
import math, os, struct, sys
import fmutest as ft
D = math.pi / 180
floor, low, W = float(os.environ["FLOOR"]), float(os.environ["LOW"]), float(os.environ["W"])
md = ft.md()
names = [v.name for v in md.modelVariables]
grf = [n for n in names if "_ground_" in n]
if len(grf) != 18:
    sys.exit("FAIL: %d ground-reaction outputs, want 18" % len(grf))
pose = {c + ".start": 22 * D for c in ("knee_angle_r", "knee_angle_l", "ankle_angle_r", "ankle_angle_l")}
def inst(real, free=()):
    b = {x: True for x in names if x.endswith(".locked") and x[:-7] not in free}
    b.update(free_pelvis=True, contact=True)
    return ft.Inst(real=dict(pose, step=0.001, **real), boolean=b)

# 1. the outputs = simulate's columns, level and sloped floor
for label, ref, real, tend in (("level floor", "level_sim.tsv", {"floor_height": floor}, 2.0),
                               ("floor sloped 4 deg (rz)", "slope_sim.tsv", {"floor_height": low - 0.005, "floor_rz": 4 * D}, 0.3)):
    sn, sr = ft.read_tsv(ref)
    cols = [sn.index(g) for g in grf]
    a = inst(real)
    a.init_done()
    worst, n = 0.0, 0
    for k, r in enumerate(sr[1:]):
        a.step(0.001)
        v = a.get(grf)
        # simulate prints 10 digits
        worst = max([worst] + [abs(x - r[c]) / (1e-9 * max(1.0, abs(r[c]))) for x, c in zip(v, cols)])
        n += 1
    last = dict(zip(grf, v))
    a.close()
    if n != int(round(tend / 0.001)) or not worst <= 1.0:
        sys.exit("FAIL: %s: %d steps, FMU vs simulate %.3g x the printed precision" % (label, n, worst))
    print("ok - %s: the 18 ground-reaction outputs = simulate -G's columns over %d steps (within %.2f of 10 printed digits)" % (label, n, worst))
    if label == "level floor":
        fy = last["r_ground_force_vy"] + last["l_ground_force_vy"]
        if not abs(fy - W) < 1e-4 * W:
            sys.exit("FAIL: standing at 2 s: vertical reactions %.3f N, weight %.3f N" % (fy, W))
        if not (last["r_ground_force_pz"] > 0.05 and last["l_ground_force_pz"] < -0.05 and last["r_ground_force_py"] == floor):
            sys.exit("FAIL: centres of pressure %r" % last)
        print("ok - standing at 2 s: vertical reactions %.3f N = weight %.3f N (within 0.01 %%); centres of pressure on the floor, z %.4f / %.4f m" %
              (fy, W, last["r_ground_force_pz"], last["l_ground_force_pz"]))

# 2. the state with the feet on the ground: the ankles free, held by PD
# torques (FMU inputs), the rest locked; save at 0.5 s
a = inst({"floor_height": floor}, free=("ankle_angle_r", "ankle_angle_l"))
a.init_done()
outs = [n for n in names if a.var[n].causality == "output"]
bits = lambda v: struct.pack("%dd" % len(v), *v)
def ctl(i):
    q = i.get(["ankle_angle_r", "ankle_angle_r.speed", "ankle_angle_l", "ankle_angle_l.speed"])
    i.set({"ankle_angle_r.torque": 300 * (22 * D - q[0]) - 20 * q[1], "ankle_angle_l.torque": 300 * (22 * D - q[2]) - 20 * q[3]})
run = []
for k in range(1000):
    ctl(a)
    a.step(0.001)
    run.append(a.get(outs))
    if k == 499:
        st = a.f.getFMUstate()
        blob = a.f.serializeFMUstate(st)
g = dict(zip(outs, run[499]))
if not (g["r_ground_force_vy"] > 100 and g["l_ground_force_vy"] > 100):
    sys.exit("FAIL: the feet are not on the ground at 0.5 s: %r" % g)
a.f.setFMUstate(st)
a.t = 0.5
if bits(a.get(outs)) != bits(run[499]):
    bad = [n for n, x, y in zip(outs, a.get(outs), run[499]) if x != y]
    sys.exit("FAIL: outputs right after the restore differ: %s" % bad[:6])
for k in range(500):
    ctl(a)
    a.step(0.001)
    if bits(a.get(outs)) != bits(run[500 + k]):
        sys.exit("FAIL: restored run differs at step %d" % k)
print("ok - feet on the ground (%.1f N, %.1f N at 0.5 s): restored, every output right after and 500 steps on bit for bit (%d outputs)" %
      (g["r_ground_force_vy"], g["l_ground_force_vy"], len(outs)))
c = inst({"floor_height": floor}, free=("ankle_angle_r", "ankle_angle_l"))
c.init_done()
s2 = c.f.deSerializeFMUstate(blob)
c.f.setFMUstate(s2)
c.t = 0.5
if bits(c.get(outs)) != bits(run[499]):
    sys.exit("FAIL: deserialised state's outputs differ")
for k in range(100):
    ctl(c)
    c.step(0.001)
    if bits(c.get(outs)) != bits(run[500 + k]):
        sys.exit("FAIL: deserialised state: step %d differs" % k)
print("ok - the serialised state (%d bytes) in another instance: outputs and 100 steps on bit for bit" % len(blob))
a.f.freeFMUstate(st); c.f.freeFMUstate(s2)
a.close(); c.close()
PY
pass "ground reactions = simulate -G; the state with the feet on the ground bit for bit"
