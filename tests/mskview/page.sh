# SPDX-License-Identifier: BSD-2-Clause
# mskview: the page in a real browser (headless Chromium) shows what the
# library's kinematics computed: counts, and the pelvis, knee (tibia origin)
# and toe positions at two frames against mskview -b (msk_kin_poses in double
# precision, not the page's data) to 1e-6 m; stills of two frames differ where
# the leg moved; no JavaScript error.
. "$TESTDIR/../lib.sh"
. "$TESTDIR/browser.shlib"
br_find
# the paper's Fig. 15 run, 0.5 s every 0.05 s
fesgen -g hip-flexion > exc.tsv 2> err.txt || die "fesgen: $(cat err.txt)"
simulate -d 0.05 -t 0.5 < exc.tsv > run.tsv 2> err.txt || die "simulate: $(cat err.txt)"
nf=$(grep -vc '^#' run.tsv)
[ "$nf" -ge 5 ] || die "run.tsv: $nf frames"
mskview -o run.html run.tsv 2> err.txt || die "mskview: $(cat err.txt)"
ls | grep -q 'tmp' && die "temporary file left: $(ls)"
grep -q 'src=.http' run.html && die "the page loads something from the network"
pass "page written ($(wc -c < run.html) bytes, $nf frames)"
mskview -b pelvis,tibia_r,toes_r run.tsv > pos.tsv 2> err.txt || die "-b: $(cat err.txt)"
last=$((nf - 1))
for k in 0 $last; do
	br "file://$PWD/run.html?frame=$k" dom$k.html --virtual-time-budget=2000 --dump-dom || die "browser: exit $? $(tail -3 dom$k.html.log)"
	s=$(status dom$k.html)
	[ -n "$s" ] && [ "$s" != "{}" ] || die "frame $k: the page filled no status: $(grep -i uncaught dom$k.html.log | head -3)"
	grep -q 'Uncaught' dom$k.html.log && die "frame $k: JavaScript error: $(grep Uncaught dom$k.html.log | head -3)"
	case $s in *'"errors":[]'*) ;; *) die "frame $k: page errors: $s" ;; esac
	pass "frame $k: page ran without a JavaScript error"
	near "$(num "$s" bodies)" 14 0 "frame $k: bodies drawn"
	near "$(num "$s" muscles)" 90 0 "frame $k: muscle paths"
	near "$(num "$s" ligaments)" 20 0 "frame $k: ligament paths"
	near "$(num "$s" frames)" "$nf" 0 "frame $k: frames"
	near "$(num "$s" frame)" "$k" 0 "frame $k: frame shown"
	row=$(grep -v '^#' pos.tsv | sed -n "$((k + 1))p")
	near "$(num "$s" time)" "$(echo "$row" | cut -f1)" 1e-9 "frame $k: time"
	i=2
	for b in pelvis tibia_r toes_r; do
		set -- $(vec "$s" $b pos)
		for a in x y z; do
			near "$1" "$(echo "$row" | cut -f$i)" 1e-6 "frame $k: $b.$a [m] (page vs msk_kin_poses)"
			i=$((i + 1)); shift
		done
	done
done
# the toes moved between the frames (the hip flexed)
set -- $(vec "$(status dom0.html)" toes_r pos); y0=$2
set -- $(vec "$(status dom$last.html)" toes_r pos); y1=$2
awk -v a="$y0" -v b="$y1" 'BEGIN { exit !(b - a > 0.05) }' || die "toes rose $y0 -> $y1 m"
pass "the toes rose from $y0 to $y1 m"
# stills: the pixels around the right toes at frame 0 differ from the last frame's
for k in 0 $last; do
	br "file://$PWD/run.html?frame=$k" /dev/null --virtual-time-budget=2000 --screenshot="$PWD/f$k.png" || die "screenshot: exit $?"
	[ -s f$k.png ] || die "no screenshot of frame $k"
done
pass "screenshots of frames 0 and $last"
command -v python3 > /dev/null || skip "no python3 to compare the images"
set -- $(vec "$(status dom0.html)" toes_r screen)
python3 - f0.png f$last.png "$1" "$2" <<'PY' || die "screenshots do not differ around the toes"
import sys, zlib, struct
def png(path):
    d = open(path, 'rb').read()
    assert d[:8] == b'\x89PNG\r\n\x1a\n'
    p, idat, w = 8, b'', 0
    while p < len(d):
        n, t = struct.unpack('>I4s', d[p:p + 8]); c = d[p + 8:p + 8 + n]; p += 12 + n
        if t == b'IHDR': w, h, bd, ct = struct.unpack('>IIBB', c[:10]); bpp = {2: 3, 6: 4}[ct]
        elif t == b'IDAT': idat += c
    raw, rows, prev, i = zlib.decompress(idat), [], bytearray(w * bpp), 0
    for y in range(h):
        f, line = raw[i], bytearray(raw[i + 1:i + 1 + w * bpp]); i += 1 + w * bpp
        for x in range(len(line)):
            a = line[x - bpp] if x >= bpp else 0; b = prev[x]; c = prev[x - bpp] if x >= bpp else 0
            if f == 1: line[x] = (line[x] + a) & 255
            elif f == 2: line[x] = (line[x] + b) & 255
            elif f == 3: line[x] = (line[x] + (a + b) // 2) & 255
            elif f == 4:
                pa, pb, pc = abs(b - c), abs(a - c), abs(a + b - 2 * c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(line); prev = line
    return w, h, bpp, rows
w, h, bpp, A = png(sys.argv[1]); _, _, bpp2, B = png(sys.argv[2])
cx, cy = int(sys.argv[3]), int(sys.argv[4])
diff = tot = 0
for y in range(max(0, cy - 30), min(h, cy + 30)):
    for x in range(max(0, cx - 30), min(w, cx + 30)):
        tot += 1
        if sum(abs(A[y][x * bpp + k] - B[y][x * bpp2 + k]) for k in range(3)) > 30: diff += 1
print("changed pixels around the toes: %d of %d" % (diff, tot))
sys.exit(0 if diff > tot // 10 else 1)
PY
pass "the image changed around the toes' place at frame 0"
