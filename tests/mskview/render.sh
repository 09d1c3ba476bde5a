# SPDX-License-Identifier: BSD-2-Clause
# mskview -l in a browser running in real time (headless Chromium driven
# over the DevTools protocol by cdp.py; no virtual-time budget): while a
# simulate log is replayed slowly, the page draws successive states: the
# drawn-state and frame counters advance, two states drawn one after the
# other are different messages of the log, in order, each drawn where
# msk_kin_poses puts it (pelvis, knee, toes to 1e-6 m, mskview -b), and
# screenshots of the two differ around the toes; no JavaScript error.
# Everything on 127.0.0.1; every wait bounded.
. "$TESTDIR/../lib.sh"
. "$TESTDIR/browser.shlib"
br_find
command -v python3 > /dev/null || skip "no python3 (the DevTools client)"
fesgen -g hip-flexion > exc.tsv 2> err.txt || die "fesgen: $(cat err.txt)"
# -R: the log written in real time, so its replay at a tenth of the speed lasts 6 s
simulate -R -d 0.01 -t 0.6 -L "file://$PWD/run.lcm?mode=w" < exc.tsv > run.tsv 2> err.txt || die "simulate: $(cat err.txt)"
mskview -b pelvis,tibia_r,toes_r run.tsv > pos.tsv || die "-b"
port=$(( 20000 + ($$ + 7919) % 20000 ))
# a tenth of real time: 6 s of stream, so a slow software renderer still
# draws several states
timeout 120 mskview -l "file://$PWD/run.lcm?speed=0.1" -P $port -Z 30 2> srv.txt &
srv=$!
i=0; until grep -q serving srv.txt; do i=$((i + 1)); [ $i -lt 100 ] || die "server: $(cat srv.txt)"; sleep 0.1; done
timeout 150 python3 - "$BR" "http://127.0.0.1:$port/?aa=0" pos.tsv "$TESTDIR" <<'PY' || die "the page did not draw successive states"
import sys, time
sys.path.insert(0, sys.argv[4])
import cdp
rows = [l.split("\t") for l in open(sys.argv[3]) if not l.startswith("#")]
b = cdp.Browser(sys.argv[1])
ok = True
def check(s, label):
    # the drawn pose against the log's message s["seq"] (row seq of run.tsv)
    global ok
    r = [float(x) for x in rows[s["seq"] - 1]]
    e = max(abs(s["pos"][n][a] - r[1 + 3 * i + a]) for i, n in enumerate(("pelvis", "tibia_r", "toes_r")) for a in range(3))
    print("%s: message %d (t = %g s) drawn; pelvis, knee, toes within %.2g m of msk_kin_poses" % (label, s["seq"], s["time"], e))
    if e > 1e-6 or abs(s["time"] - r[0]) > 1e-9:
        ok = False
try:
    b.goto(sys.argv[2])
    b.wait("window.MSKSTAT && MSKSTAT.drawn >= 1", 40)
    s1, f1, d1 = b.status(), b.eval("MSKSTAT.frames"), b.eval("MSKSTAT.drawn")
    b.screenshot("a.png")
    s1 = b.status()
    check(s1, "first")
    # a state 10 messages (0.1 s of the run) on, or the last
    b.wait("MSKSTAT.drawn > %d && JSON.parse(document.getElementById('status').textContent).seq >= %d" % (d1, min(s1["seq"] + 10, len(rows))), 60)
    s2, f2, d2 = b.status(), b.eval("MSKSTAT.frames"), b.eval("MSKSTAT.drawn")
    b.screenshot("b.png")
    s2 = b.status()
    check(s2, "later")
    seqs = b.eval("MSKSTAT.seqs")
    print("states drawn %d -> %d, animation frames %d -> %d, messages drawn: %s" % (d1, d2, f1, f2, seqs))
    if not (s2["seq"] > s1["seq"] and f2 > f1 and all(x < y for x, y in zip(seqs, seqs[1:]))):
        print("counters or order wrong"); ok = False
    if not s2["inorder"] or s2["errors"] or b.console_errors():
        print("errors: %s %s" % (s2["errors"], b.console_errors())); ok = False
    cx, cy = s1["screen"]["toes_r"]
    d, t = cdp.changed("a.png", "b.png", cx, cy)
    print("pixels changed around the toes between the two screenshots: %d of %d" % (d, t))
    if d * 20 < t:
        ok = False
finally:
    b.close()
sys.exit(0 if ok else 1)
PY
pass "the live page drew successive states of the log, in order, where the library puts them"
kill -0 $srv 2> /dev/null || die "the server ended early: $(cat srv.txt)"
kill $srv; wait $srv 2> /dev/null
pass "server stopped"
