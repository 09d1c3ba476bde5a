# SPDX-License-Identifier: BSD-2-Clause
# External joint torques through the FMU (knee_angle_r.torque), closed loop
# at 100 Hz in FMPy.
# 1. The README's loop (examples/fmu_pd.py): PD holds the hanging knee at
#    30 deg with the muscles off, within 1 deg over the last second.
# 2. The loop against an independent expectation: the shank and foot on the
#    coupled knee as a one-degree-of-freedom system,
#        J(q) q'' + J'(q) q'^2 / 2 = tau - G(q),
#    with J(q) and G(q) from inverse dynamics (invdyn: recursive
#    Newton-Euler, not the forward ODE model), driven by the same
#    zero-order-hold PD law and integrated in Python (RK4, 0.1 ms).  Muscles
#    at 1e-6 F0, passive moments off, every other coordinate locked, the
#    knee between 72 and 88 deg, where no knee ligament is taut (checked),
#    so the FMU's knee carries gravity, inertia and the torque only.  Checks:
#    the trajectory, the steady state (tau = kp e = G(q_ss)), and the
#    linearised second-order estimate (natural frequency, damping ratio
#    -> overshoot and peak time).
. "$TESTDIR/../lib.sh"
. "$TESTDIR/setup.inc"
"$PY" "$ROOT/examples/fmu_pd.py" "$MSK_FMU" 3 > pd.txt || die "fmu_pd.py: $(tail -3 pd.txt)"
w=$(awk '/^## largest/ {print $(NF-1)}' pd.txt)
awk -v w="$w" 'BEGIN { exit !(w <= 1) }' || die "knee error $w deg"
pass "README's loop: PD at 100 Hz holds the hanging knee at 30 deg within $w deg"

# inverse dynamics of the hanging leg: every free coordinate at its default;
# the patella's mass (86 g) out of the model, as msk_sim lumps it into the
# femur (a driven body: lib/msk_sim.h), which is locked here (with it, G is
# 0.0064 N m larger at 80 deg)
coords="$MSK_SHAREDIR/models/default/coords.tsv"
cp -R "$MSK_SHAREDIR/models/default" nopat
awk -F'\t' -v OFS='\t' '$1 == "patella_r" { $2 = 1e-6 } { print }' "$MSK_SHAREDIR/models/default/bodies.tsv" > nopat/bodies.tsv
grep -q '^patella_r	1e-06	' nopat/bodies.tsv || die "no patella_r row in bodies.tsv"
hold=$(awk -F'\t' '!/^#/ && $10 == "-" { l = $1; sub(/_r$/, "_l", l); if ($1 != "knee_angle_r") printf "%s%s=%s", (n++ ? "," : ""), $1, $7; if (l != $1) printf ",%s=%s", l, $7 }' "$coords")
# G(q): a ramp of 1 deg/s from 60 to 120 deg (q'' = 0, q'^2 J'/2 < 1e-5 N m)
awk 'BEGIN { print "# time[s]\tknee_angle_r[deg]"; for (i = 0; i <= 600; i++) printf "%.2f\t%.10g\n", i / 10, 60 + i / 10 }' > ramp.tsv
invdyn -m ./nopat -W -f -1 -q -p "$hold" ramp.tsv > ramp_id.tsv || die "invdyn ramp"
# J(q): q = qc + a (t - 0.1)^2 / 2, a = 1 rad/s^2: at t = 0.1 s, q' = 0 and
# the moment is J(qc) a + G(qc)
: > acc.txt
for qc in 60 70 80 90 100 110 120; do
	awk -v qc="$qc" 'BEGIN { print "# time[s]\tknee_angle_r[deg]"; for (i = 0; i <= 200; i++) { t = i / 1000; printf "%.3f\t%.12g\n", t, qc + 0.5 * (t - 0.1) ^ 2 * 180 / 3.14159265358979 } }' > acc$qc.tsv
	invdyn -m ./nopat -W -f -1 -q -p "$hold" acc$qc.tsv > acc${qc}_id.tsv || die "invdyn acc $qc"
	printf '%s\t%s\n' "$qc" "$(col acc${qc}_id.tsv knee_angle_r_moment | sed -n 101p)" >> acc.txt
done
"$PY" - <<'PY' || die "PD against the 1-DOF model"
import math, sys
import fmutest as ft
D = math.pi / 180
# G(q) on the ramp (N m that hold the knee; positive flexing), J(q)
n, rows = ft.read_tsv("ramp_id.tsv")
ik = n.index("knee_angle_r_moment")
gq = [(60 + r[0]) * D for r in rows]
gv = [r[ik] for r in rows]
acc = [tuple(map(float, l.split())) for l in open("acc.txt")]
Jq = [a[0] * D for a in acc]
def interp(xs, ys, x):
    k = max(0, min(len(xs) - 2, int((x - xs[0]) / (xs[1] - xs[0]))))
    w = (x - xs[k]) / (xs[k + 1] - xs[k])
    return ys[k] + w * (ys[k + 1] - ys[k])
G = lambda q: interp(gq, gv, q)
Jv = [a[1] - G(q) for a, q in zip(acc, Jq)]
J = lambda q: interp(Jq, Jv, q)
dJ = lambda q: (J(q + 1e-4) - J(q - 1e-4)) / 2e-4
print("## J(q) kg m^2 at 60..120 deg:", " ".join("%.4f" % j for j in Jv))
if not all(0.2 < j < 1.0 for j in Jv):
    sys.exit("FAIL: J(q) from invdyn out of any plausible range")

kp, kd, dt = 400.0, 8.5, 0.01
q0, ref, tend = 87 * D, 82 * D, 3.0
md = ft.md()
names = [v.name for v in md.modelVariables]
ligs = [x for x in names if x.endswith(".force") and x[:-6] + ".F0_scale" not in names and x.endswith("_r.force")]
def run(h):
    """the FMU in the loop at step h: the knee at each sample, the largest ligament force"""
    real = {"step": h, "knee_angle_r.start": q0}
    real.update({x: 1e-6 for x in names if x.endswith(".F0_scale")})
    boolean = {x: True for x in names if x.endswith(".locked") and x != "knee_angle_r.locked"}
    boolean["passive"] = False
    a = ft.Inst(real=real, boolean=boolean)
    a.init_done()
    q, qd = a.get(["knee_angle_r", "knee_angle_r.speed"])
    out, lig = [q], 0.0
    for k in range(int(round(tend / dt))):
        a.set({"knee_angle_r.torque": kp * (ref - q) - kd * qd})
        a.step(dt)
        q, qd = a.get(["knee_angle_r", "knee_angle_r.speed"])
        lig = max([lig] + [abs(v) for v in a.get(ligs)])
        out.append(q)
    a.close()
    return out, lig
# the 1-DOF model, the same controller and hold
def f(x, tau):
    return (x[1], (tau - G(x[0]) - 0.5 * dJ(x[0]) * x[1] ** 2) / J(x[0]))
x, mod = [q0, 0.0], [q0]
for k in range(int(round(tend / dt))):
    tau = kp * (ref - x[0]) - kd * x[1]
    for s in range(100):
        hh = dt / 100
        k1 = f(x, tau); k2 = f([x[0] + hh / 2 * k1[0], x[1] + hh / 2 * k1[1]], tau)
        k3 = f([x[0] + hh / 2 * k2[0], x[1] + hh / 2 * k2[1]], tau); k4 = f([x[0] + hh * k3[0], x[1] + hh * k3[1]], tau)
        x = [x[i] + hh / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]) for i in range(2)]
    mod.append(x[0])
fmu, lig = run(0.001)
fmu2, lig2 = run(0.0005)
# a ligament's toe region: below 0.05 N, under 5 mN m about the knee
# (0.05 % of G)
lig = max(lig, lig2)
print("## largest knee ligament force over the runs: %.3g N" % lig)
if lig > 0.05:
    sys.exit("FAIL: a knee ligament carried %.3g N: the 1-DOF model lacks ligaments" % lig)
if min(fmu) < 72 * D or max(fmu) > 88 * D:
    sys.exit("FAIL: the knee went to %.2f..%.2f deg, beyond the ligament-free range" % (min(fmu) / D, max(fmu) / D))
d1 = max(abs(p - m) for p, m in zip(fmu, mod)) / D
d2 = max(abs(p - m) for p, m in zip(fmu2, mod)) / D
dx = max(abs(2 * p2 - p - m) for p, p2, m in zip(fmu, fmu2, mod)) / D
print("## knee, FMU vs the 1-DOF model from invdyn over %g s at 100 Hz: largest difference %.4f deg (step 1 ms), %.4f deg (0.5 ms), "
      "%.5f deg extrapolated to step 0" % (tend, d1, d2, dx))
# ODE's step is first order: the difference halves with the step, and the
# limit is the 1-DOF model (a 5 deg step, 1.9 deg overshoot)
if not (d1 < 0.1 and 1.7 < d1 / d2 < 2.3 and dx < 0.005):
    sys.exit("FAIL: FMU vs the 1-DOF model: %.4f, %.4f deg, extrapolated %.5f deg" % (d1, d2, dx))
# steady state: kp e = G(q_ss)
qss = fmu[-1]
tss, gss = kp * (ref - qss), G(qss)
print("## steady state %.4f deg: kp e = %.5f N m, invdyn G(q_ss) = %.5f N m" % (qss / D, tss, gss))
# the muscles at 1e-6 F0 and the ligaments' toe: below 1 mN m
if not abs(tss - gss) < 0.001:
    sys.exit("FAIL: steady-state torque %.5f vs invdyn's %.5f N m" % (tss, gss))
# second-order estimate, linearised at the steady state
kq = kp + (G(qss + 1e-4) - G(qss - 1e-4)) / 2e-4
wn, z = math.sqrt(kq / J(qss)), kd / (2 * math.sqrt(kq * J(qss)))
wd = wn * math.sqrt(1 - z * z)
os_lin, tp_lin = math.exp(-z * math.pi / math.sqrt(1 - z * z)), math.pi / wd
kpk = min(range(len(fmu)), key=lambda i: fmu[i])
os_f, tp_f = (qss - fmu[kpk]) / (q0 - qss), kpk * dt
print("## linearised: wn %.2f rad/s, zeta %.3f: overshoot %.1f %%, peak at %.3f s; FMU %.1f %% at %.2f s" % (wn, z, 100 * os_lin, tp_lin, 100 * os_f, tp_f))
# the same second-order plant under the sampled PD (zero-order hold at
# 100 Hz: the loop's lag is what lifts the overshoot above the continuous
# estimate's): the overshoot within 10 % of itself, the peak within a sample
Jl, gl = J(qss), kq - kp
xl, lin = [q0, 0.0], [q0]
for k in range(int(round(tend / dt))):
    tau = kp * (ref - xl[0]) - kd * xl[1]
    for s in range(100):
        hh = dt / 100
        fl = lambda y: (y[1], (tau - gss - gl * (y[0] - qss)) / Jl)
        k1 = fl(xl); k2 = fl([xl[0] + hh / 2 * k1[0], xl[1] + hh / 2 * k1[1]])
        k3 = fl([xl[0] + hh / 2 * k2[0], xl[1] + hh / 2 * k2[1]]); k4 = fl([xl[0] + hh * k3[0], xl[1] + hh * k3[1]])
        xl = [xl[i] + hh / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]) for i in range(2)]
    lin.append(xl[0])
kl = min(range(len(lin)), key=lambda i: lin[i])
os_s, tp_s = (qss - lin[kl]) / (q0 - qss), kl * dt
print("## sampled second-order: overshoot %.1f %% at %.2f s" % (100 * os_s, tp_s))
if not (abs(os_f - os_s) < 0.1 * os_s and abs(tp_f - tp_s) < 0.011 and abs(tp_lin - tp_f) < 0.02):
    sys.exit("FAIL: overshoot/peak time %.3f/%.3f vs sampled second-order %.3f/%.3f (continuous %.3f/%.3f)" % (os_f, tp_f, os_s, tp_s, os_lin, tp_lin))
PY
pass "PD through the FMU's knee torque = the 1-DOF invdyn model (trajectory, steady state, second-order estimate)"
