# SPDX-License-Identifier: BSD-2-Clause
# mskview -G: a free-pelvis standing run on a floor (simulate -F -G, as
# tests/simulate/contact.sh) drawn in headless Chromium: the page's scene
# graph holds the model's 12 contact spheres, the floor and the scene's box
# where the scene table puts it; each sphere's drawn centre agrees with
# simulate's own contact point of that sphere (level floor: the point is
# under the centre, at (centre - r + floor) / 2 in height) to 0.1 mm; each
# foot's arrow, read back from its drawn pose and length, is simulate's
# ground reaction (r_/l_ground_force_v*) at its centre of pressure (_p*).
. "$TESTDIR/../lib.sh"
. "$TESTDIR/browser.shlib"
br_find
command -v python3 > /dev/null || skip "no python3 to read the page's scene graph"
contact_setup 1
printf "$hdr"'floor\t0\t%s\t0\t-\t-\t-\t0\t0\nbox\t0.8\t%s\t0.3\t0.4\t0.1\t0.5\t30\t0\n' "$floor" "$floor" > level.tsv
run="simulate -z -F -p $pose -K $lock -G level.tsv -t 0.3 -d 0.1 zero.tsv"
$run > stand.tsv 2> err.txt || die "standing run: $(cat err.txt)"
$run -s s1_,s2_,s3_,s4_,s5_,s6_ > spheres.tsv 2> err.txt || die "sphere columns: $(cat err.txt)"
mskview -G level.tsv -o stand.html stand.tsv 2> err.txt || die "mskview: $(cat err.txt)"
pass "a free-pelvis run with ground contact makes a page ($(wc -c < stand.html) bytes)"
last=$(( $(grep -vc '^#' stand.tsv) - 1 ))
br "file://$PWD/stand.html?frame=$last&aa=0" dom.html --virtual-time-budget=3000 --dump-dom || die "browser: exit $?"
status dom.html > st.json
python3 - st.json stand.tsv spheres.tsv "$share/contact.tsv" "$floor" <<'PY' || die "the scene graph does not hold what simulate computed"
import json, sys
st = json.load(open(sys.argv[1]))
def table(path):
    rows = [l.rstrip("\n").split("\t") for l in open(path) if not l.startswith("##")]
    names = [c.split("[")[0] for c in rows[0]]
    names[0] = names[0][2:]
    return names, [[float(x) for x in r] for r in rows[1:]]
floor = float(sys.argv[5])
ok = True
def check(what, got, want, tol):
    global ok
    good = abs(got - want) <= tol
    ok &= good
    if not good:
        print("FAIL %s: %.9g, want %.9g +- %g" % (what, got, want, tol))
    return abs(got - want)
c = st["contact"]
radius = {l.split("\t")[0]: float(l.split("\t")[5]) for l in open(sys.argv[4]) if not l.startswith("#")}
# contact.tsv lists the right foot's; the left's are their mirror images (_l)
radius.update({k[:-2] + "_l": v for k, v in list(radius.items()) if k.endswith("_r")})
check("contact spheres drawn", c["spheres"], len(radius), 0)
check("floor drawn", c["floor"], 1, 0)
check("floor height", c["floor_p"][1], floor, 1e-9)
check("boxes drawn", c["boxes"], 1, 0)
for i, want in enumerate((0.8, floor, 0.3)):
    check("box centre " + "xyz"[i], c["box_c"][0][i], want, 1e-9)
check("errors", len(st["errors"]), 0, 0)
print("drawn: %d spheres, floor at %.6f m, %d box" % (c["spheres"], c["floor_p"][1], c["boxes"]))
n, rows = table(sys.argv[3])
last = rows[-1]
check("frame time", st["time"], last[0], 1e-9)
emax = 0
for s, r in radius.items():
    x, y, z = (last[n.index("%s.point_%s" % (s, a))] for a in "xyz")
    cx, cy, cz = c["centres"][s]
    # 0.1 mm: simulate's contact points are those of its last force
    # evaluation, within the step before the state written (feet settling
    # at ~1 cm/s: ~1e-5 m); a wrong body, offset or root pose is off by cm
    emax = max(emax, check(s + " centre x", cx, x, 1e-4), check(s + " centre z", cz, z, 1e-4),
               check(s + " centre y", cy, 2 * y - floor + radius[s], 1e-4))
print("%d sphere centres vs simulate's contact points: within %.3g m" % (len(radius), emax))
n, rows = table(sys.argv[2])
last = rows[-1]
for side in "rl":
    a = c["arrows"]["grf_" + side]
    F = [last[n.index("%s_ground_force_v%s" % (side, x))] for x in "xyz"]
    P = [last[n.index("%s_ground_force_p%s" % (side, x))] for x in "xyz"]
    check(side + " arrow shown", a["visible"], True, 0)
    ef = max(check("%s force %s" % (side, x), a["f"][i], F[i], 1e-4 * abs(F[1]) + 1e-3) for i, x in enumerate("xyz"))
    ep = max(check("%s COP %s" % (side, x), a["o"][i], P[i], 1e-6) for i, x in enumerate("xyz"))
    print("%s foot: arrow %s N (table %s N, within %.2g N) at %s m (within %.2g m)"
          % (side, ["%.2f" % v for v in a["f"]], ["%.2f" % v for v in F], ef, ["%.4f" % v for v in a["o"]], ep))
sys.exit(0 if ok else 1)
PY
pass "spheres, floor, box and both feet's ground-reaction arrows drawn where simulate puts them"
# a bad scene: file:line:col, exit 1, no page
printf "$hdr"'box\t1\t0.05\t0\t0.4\t0\t1\t0\t0\n' > bad.tsv
expect_fail 1 "bad.tsv:2:6: box size sy must be > 0" mskview -G bad.tsv -o never.html stand.tsv
[ ! -e never.html ] || die "a page written for a bad scene"
pass "no page for a bad scene"
