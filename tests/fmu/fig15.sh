# SPDX-License-Identifier: BSD-2-Clause
# The paper's Fig. 15 stimulation (fesgen -g hip-flexion_r) through the
# FMU's inputs gives simulate's hip-flexion curve for the same excitations
# and step, within 1e-9 rad over 1 s, in the default and the fast mode.
. "$TESTDIR/../lib.sh"
. "$TESTDIR/setup.inc"
fesgen -g hip-flexion_r -t 1 > exc.tsv || die "fesgen"
simulate -d 0.001 -s time,hip_flexion_r,knee_angle_r exc.tsv > sim.tsv || die "simulate"
simulate -f -k 0.004 -d 0.004 -s time,hip_flexion_r,knee_angle_r exc.tsv > simf.tsv || die "simulate -f"
"$PY" - <<'PY' || die "fig15"
import math, sys
import fmutest as ft
names, rows = ft.read_tsv("exc.tsv")
for fast, h, ref in ((False, 0.001, "sim.tsv"), (True, 0.004, "simf.tsv")):
    sn, sr = ft.read_tsv(ref)
    ih, ik = sn.index("hip_flexion_r"), sn.index("knee_angle_r")
    want = {round(r[0] / h): r for r in sr}
    inst = ft.Inst(real={"step": h}, boolean={"fast": fast})
    worst, n, peak = 0.0, 0, 0.0
    for t, i in ft.feed(inst, names, rows, h, 1.0):
        q = i.get(["hip_flexion_r", "knee_angle_r"])
        r = want[round(t / h)]
        for a, b in ((q[0], r[ih]), (q[1], r[ik])):
            worst = max(worst, abs(a - b * math.pi / 180))
        peak = max(peak, r[ih])
        n += 1
    inst.close()
    mode = "fast" if fast else "default"
    if n != len(sr) - 1 or peak < 10:
        sys.exit("FAIL: %s: %d steps compared of %d rows, peak %g deg" % (mode, n, len(sr), peak))
    # simulate prints %.10g degrees: 5e-9 deg of rounding at most
    if not worst <= 1e-9:
        sys.exit("FAIL: %s mode: FMU vs simulate %.3g rad" % (mode, worst))
    print("ok - %s mode, step %g: %d steps, hip flexion peak %.3f deg, FMU - simulate <= %.2g rad" % (mode, h, n, peak, worst))
PY
pass "Fig. 15 through the FMU = simulate (default and fast mode)"
