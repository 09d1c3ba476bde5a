# SPDX-License-Identifier: BSD-2-Clause
# mskview's packed path points (lib/view.c msk_view_pack_points, decoded by
# view_page.js): the page's data is at most half its size with float32
# points (-F), and the points the browser decodes (headless Chromium over
# the DevTools protocol) are the float32 ones (read from the -F page's own
# base64, not through the page's decoder) within 0.1 mm, the error the page
# states being the one seen.
. "$TESTDIR/../lib.sh"
. "$TESTDIR/browser.shlib"
br_find
command -v python3 > /dev/null || skip "no python3 (the DevTools client)"
fesgen -g hip-flexion > exc.tsv 2> err.txt || die "fesgen: $(cat err.txt)"
simulate -d 0.01 -t 1 < exc.tsv > run.tsv 2> err.txt || die "simulate: $(cat err.txt)"
mskview -o p.html run.tsv 2> err.txt || die "mskview: $(cat err.txt)"
mskview -F -o f.html run.tsv 2> err.txt || die "mskview -F: $(cat err.txt)"
# the data: from the page's data object on (three.js is the same in both)
dp=$(sed -n '/^var MSK = {/,$p' p.html | wc -c); df=$(sed -n '/^var MSK = {/,$p' f.html | wc -c)
awk -v a="$dp" -v b="$df" 'BEGIN { exit !(a > 0 && a <= 0.5 * b) }' || die "packed data $dp bytes, float32 $df: not halved"
pass "the page's data: $dp bytes packed, $df with float32 points (ratio $(awk -v a="$dp" -v b="$df" 'BEGIN { printf "%.3f", a / b }'))"
timeout 150 python3 - "$BR" "file://$PWD/p.html?frame=0&aa=0" f.html "$TESTDIR" <<'PY' || die "decoded points"
import array, base64, re, sys
sys.path.insert(0, sys.argv[4])
import cdp
html = open(sys.argv[3]).read()
m = re.search(r',\nP:((?:"[^"]*"\+?)+),\nlen:', html)
ref = array.array("f", b"".join(base64.b64decode(c) for c in re.findall(r'"([^"]*)"', m.group(1))))
with cdp.Browser(sys.argv[1]) as b:
    b.goto(sys.argv[2])
    b.wait("window.MSKPOINTS !== undefined", 60)
    got = b.eval("""(function () { var u = new Uint8Array(MSKPOINTS.buffer), s = "", i;
        for (i = 0; i < u.length; i += 8192) s += String.fromCharCode.apply(null, u.subarray(i, i + 8192));
        return btoa(s); })()""", 120)
    stated = b.eval("MSK.pk.err")
    errors = b.status().get("errors", ["no status"]) + b.console_errors()
dec = array.array("f", base64.b64decode(got))
if len(dec) != len(ref):
    print("decoded %d numbers, float32 page %d" % (len(dec), len(ref))); sys.exit(1)
e = max(abs(x - y) for x, y in zip(dec, ref))
print("%d path points decoded by the page: within %.3g m of float32 (stated %.3g m); errors %s" % (len(ref) // 3, e, stated, errors))
sys.exit(0 if 0 < e < 1e-4 and abs(e - stated) < 1e-12 and not errors else 1)
PY
pass "the page decodes the packed points within 0.1 mm, the error it states"
