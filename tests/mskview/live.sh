# SPDX-License-Identifier: BSD-2-Clause
# mskview -l: a simulate run's file:// LCM log replayed (?speed=0.25) to headless
# Chromium: the page got the states in order and its last pose is the log's
# last state (positions against msk_kin_poses, mskview -b, to 1e-6 m); a client
# that leaves mid-stream leaves the server running, a second client gets the
# stream; 404 for anything else; a port in use and a damaged message exit 1.
# Everything on 127.0.0.1, each step bounded by timeout.
. "$TESTDIR/../lib.sh"
. "$TESTDIR/../lcmlog.sh"
. "$TESTDIR/browser.shlib"
br_find
command -v curl > /dev/null || skip "no curl"
command -v python3 > /dev/null || skip "no python3 (the DevTools client)"
fesgen -g hip-flexion > exc.tsv 2> err.txt || die "fesgen: $(cat err.txt)"
simulate -d 0.01 -t 0.6 -L "file://$PWD/run.lcm?mode=w" < exc.tsv > run.tsv 2> err.txt || die "simulate: $(cat err.txt)"
nf=$(grep -vc '^#' run.tsv)
mskview -b pelvis,tibia_r,toes_r run.tsv > pos.tsv || die "-b"
row=$(grep -v '^#' pos.tsv | tail -1)
port=$(( 20000 + $$ % 20000 ))
timeout 240 mskview -v -l "file://$PWD/run.lcm?speed=0.25" -P $port -Z 180 2> srv.txt &
srv=$!
i=0; until grep -q serving srv.txt; do i=$((i + 1)); [ $i -lt 100 ] || die "server: $(cat srv.txt)"; sleep 0.1; done
pass "serving on 127.0.0.1:$port"
c=$(curl -s -o /dev/null -w '%{http_code}' "http://127.0.0.1:$port/etc/passwd")
[ "$c" = 404 ] || die "/etc/passwd: HTTP $c, want 404"
c=$(curl -s -o page.html -w '%{http_code}' "http://127.0.0.1:$port/")
[ "$c" = 200 ] && grep -q 'live:1' page.html || die "/: HTTP $c"
pass "/ is the page, anything else 404"
# a client that leaves mid-stream (the replay starts with it)
timeout 1 curl -s -N "http://127.0.0.1:$port/stream" > part.txt
grep -q '^data: {"utime"' part.txt || die "no event in the first 1 s: $(head -c 200 part.txt)"
grep -o '"seq":[0-9]*' part.txt | cut -d: -f2 > seq.txt
awk 'NR > 1 && $1 <= p { exit 1 } { p = $1 } END { exit NR < 2 }' seq.txt || die "stream order: $(tr '\n' ' ' < seq.txt)"
pass "the stream's states in order, thinned: messages $(tr '\n' ' ' < seq.txt)"
kill -0 $srv 2> /dev/null || die "the server ended when a client left: $(cat srv.txt)"
pass "a client leaving mid-stream leaves the server running"
for who in first second; do
	# in real time over the DevTools protocol (cdp.py, as render.sh): under a
	# virtual-time budget an idle page's clock runs ahead of the replay, and
	# the page pulls its states only once its first frame is drawn, so the
	# dump could come before any state (it did, on an idle machine); bounded
	timeout 150 python3 - "$BR" "http://127.0.0.1:$port/" "$nf" "$TESTDIR" > dom.html 2> dom.html.log <<'PY' || { kill -0 $srv || { wait $srv; echo "server exit $?: $(cat srv.txt)"; }; die "$who browser: $(tail -2 dom.html.log)"; }
import json, sys
sys.path.insert(0, sys.argv[4])
import cdp
b = cdp.Browser(sys.argv[1])
try:
    b.goto(sys.argv[2])
    # the page has shown the log's last state, or the end of the stream
    b.wait("(function () { var e = document.getElementById('status'); var s = e && e.textContent ? JSON.parse(e.textContent) : {};"
           " return s.ended || s.seq >= %d; })()" % int(sys.argv[3]), 120)
    print('<pre id="status">' + json.dumps(b.status(), separators=(",", ":")) + "</pre>")
    for e in b.console_errors():
        sys.stderr.write("Uncaught (console) %s\n" % e)
finally:
    b.close()
PY
	s=$(status dom.html)
	grep -q Uncaught dom.html.log && die "JavaScript error: $(grep Uncaught dom.html.log | head -3)"
	case $s in *'"inorder":true'*) ;; *) die "$who: states out of order: $s" ;; esac
	[ "$(num "$s" received)" -ge 1 ] || die "$who: no state received: $s"
	near "$(num "$s" seq)" "$nf" 0 "$who browser: the last state shown is message $nf of the log"
	near "$(num "$s" time)" "$(echo "$row" | cut -f1)" 1e-9 "$who browser: its time"
	i=2
	for b in pelvis tibia_r toes_r; do
		set -- $(vec "$s" $b pos)
		for a in x y z; do
			near "$1" "$(echo "$row" | cut -f$i)" 1e-6 "$who browser: $b.$a [m] (page vs msk_kin_poses)"
			i=$((i + 1)); shift
		done
	done
done
kill -0 $srv 2> /dev/null || die "server ended early"
# the port is taken
expect_fail 1 "cannot listen on 127.0.0.1:$port: the port is in use" mskview -l "file://$PWD/run.lcm" -P $port -Z 0
kill $srv; wait $srv 2> /dev/null
# a damaged message: msk_state_t with nq = -1
{ oct $(fingerprint run.lcm); be64 1; dbl 0; be32 -1; } > bad.msg
event 0 MSK_STATE bad.msg > bad.lcm
expect_fail 1 "LCM MSK_STATE:1" timeout 20 mskview -l "file://$PWD/bad.lcm" -P $((port + 1)) -Z 0
expect_fail 2 "mode=" mskview -l "file://$PWD/run.lcm?mode=w" -P $((port + 1)) -Z 0
