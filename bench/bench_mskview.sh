# SPDX-License-Identifier: BSD-2-Clause
# bench_mskview.sh -- the viewer: page writing speed and size for 10 s of the
# full default model at 100 Hz, and the live server's cost per shown state
# (receipt of msk_state_t to the event queued: kinematics, 110 paths, JSON)
# when a 1 kHz log is replayed at its own pace and thinned to 60 Hz.
B=${MSK_BIN:?}
d=$(mktemp -d)
trap 'rm -rf "$d"' EXIT
"$B/fesgen" -g hip-flexion -t 10 2> /dev/null > "$d/exc.tsv" || "$B/fesgen" -g hip-flexion > "$d/exc.tsv"
"$B/simulate" -d 0.001 -t 1 -L "file://$d/run.lcm?mode=w" < "$d/exc.tsv" > /dev/null 2>&1 || { echo "bench_mskview: simulate failed"; exit 1; }
"$B/simulate" -d 0.01 -t 10 < "$d/exc.tsv" > "$d/run.tsv" 2> /dev/null
t0=$(date +%s.%N)
"$B/mskview" -o "$d/run.html" "$d/run.tsv" || exit 1
t1=$(date +%s.%N)
# the baseline in the same run: the same frames' kinematics alone (-b: body
# origins, no paths, no page)
t2=$(date +%s.%N)
"$B/mskview" -b pelvis,femur_r,tibia_r,calcn_r "$d/run.tsv" > /dev/null || exit 1
t3=$(date +%s.%N)
echo "mskview page: $(grep -vc '^#' "$d/run.tsv") frames in $(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }') s, $(wc -c < "$d/run.html") bytes;" \
	"the kinematics alone (-b, 4 bodies) $(awk -v a="$t2" -v b="$t3" 'BEGIN { printf "%.2f", b - a }') s in the same run: ratio" \
	"$(awk -v a="$t0" -v b="$t1" -v c="$t2" -v e="$t3" 'BEGIN { printf "%.1f", (e > c ? (b - a) / (e - c) : 0) }')"
port=$(( 20000 + $$ % 20000 ))
"$B/mskview" -v -l "file://$d/run.lcm?speed=1" -P $port -Z 0 2> "$d/srv.txt" &
srv=$!
sleep 0.5
timeout 5 curl -s -N "http://127.0.0.1:$port/stream" > "$d/sse.txt" 2> /dev/null
wait $srv
echo "mskview live (1 kHz log at speed 1 -> 60 Hz): $(grep 'states received' "$d/srv.txt" | sed 's/^mskview: //')"
echo "  events to one client: $(grep -c '^data:' "$d/sse.txt")"
# The packed page against float32 points (-F), same run
"$B/mskview" -F -o "$d/f32.html" "$d/run.tsv" || exit 1
echo "mskview page size: packed $(wc -c < "$d/run.html") bytes, float32 points (-F) $(wc -c < "$d/f32.html") bytes, ratio $(awk -v a="$(wc -c < "$d/run.html")" -v b="$(wc -c < "$d/f32.html")" 'BEGIN { printf "%.3f", a / b }'), decode error bound $(grep -o 'pk:{step:[^,]*,err:[^,]*' "$d/run.html" | sed 's/.*err://') m"
# Browser side, live: simulate -R publishes the full model at 1 kHz over
# LCM tcpq:// (a hub on 127.0.0.1, tests/tcpq_hub.py), mskview -l
# thins it to 60 Hz and serves headless Chromium (driven over the DevTools
# protocol, real time); the page notes, per drawn state, the time from the
# msk_state_t's utime (publication) to the end of its drawing and to its
# pixels (a one-pixel readPixels), and counts its frames.
BR=$(command -v chromium-headless-shell || command -v chromium || true)
if [ -z "$BR" ] || ! command -v python3 > /dev/null; then echo "mskview browser latency: skipped (no headless Chromium or python3)"; exit 0; fi
T=$(cd "$(dirname "$0")/../tests/mskview" && pwd)
python3 "$T/../tcpq_hub.py" -l "$d/hub.lat" "$d/hub" 200 &
hub=$!
i=0; until [ -s "$d/hub" ]; do i=$((i + 1)); [ $i -lt 100 ] || { echo "bench_mskview: no hub"; exit 1; }; sleep 0.05; done
hp=$(cat "$d/hub")
for aa in 1 0; do
	port2=$((port + 1 + aa))
	"$B/mskview" -v -l "tcpq://127.0.0.1:$hp" -P $port2 2> "$d/srv$aa.txt" &
	srv=$!
	i=0; until grep -q serving "$d/srv$aa.txt"; do i=$((i + 1)); [ $i -lt 100 ] || { echo "bench_mskview: $(cat "$d/srv$aa.txt")"; exit 1; }; sleep 0.1; done
	timeout 150 python3 - "$BR" "http://127.0.0.1:$port2/?sync=1&aa=$aa" "$B/simulate" "tcpq://127.0.0.1:$hp" "$d/exc.tsv" "$T" "$aa" <<'PY'
import subprocess, sys, time
sys.path.insert(0, sys.argv[6])
import cdp
br, url, sim, lcm, exc, aa = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4], sys.argv[5], sys.argv[7]
b = cdp.Browser(br, 1000, 800)
try:
    b.goto(url)
    b.wait("window.MSKSTAT && MSKSTAT.frames >= 1", 60)
    time.sleep(1)
    f0, t0 = b.eval("MSKSTAT.frames"), time.time()
    r = subprocess.run([sim, "-R", "-d", "0.001", "-t", "4", "-L", lcm], stdin=open(exc), stdout=subprocess.DEVNULL,
                       stderr=subprocess.DEVNULL, timeout=120)
    f1, t1 = b.eval("MSKSTAT.frames"), time.time()
    lat, px, n = b.eval("MSKSTAT.lat"), b.eval("MSKSTAT.latpx") or [], b.eval("MSKSTAT.drawn")
    size = b.eval("[window.innerWidth, window.innerHeight]")
    # the first states fall in the page's warm-up: the steady part only
    lat, px = lat[len(lat) // 10:], px[len(px) // 10:]
    print("mskview browser (%dx%d, antialias %s, simulate -R exit %d): %d states drawn in %.1f s, %.1f frames/s;"
          " publish -> drawn: median %.1f ms, p95 %.1f ms, max %.1f ms; -> pixels: median %.1f ms, p95 %.1f ms"
          % (size[0], size[1], "on" if aa == "1" else "off", r.returncode, n, t1 - t0, (f1 - f0) / (t1 - t0),
             cdp.percentile(lat, 50), cdp.percentile(lat, 95), max(lat) if lat else float("nan"),
             cdp.percentile(px, 50), cdp.percentile(px, 95)))
finally:
    b.close()
PY
	kill $srv 2> /dev/null; wait $srv 2> /dev/null
	echo "  server: $(grep 'states received' "$d/srv$aa.txt" | sed 's/^mskview: //')"
done
kill $hub 2> /dev/null; wait $hub 2> /dev/null
[ -s "$d/hub.lat" ] && echo "  LCM tcpq publish -> hub receipt: $(sort -n "$d/hub.lat" | awk '{ a[NR] = $1 } END { printf "median %.2f ms, p95 %.2f ms (%d messages)", a[int(NR / 2) + 1] / 1000, a[int(NR * 0.95) + 1] / 1000, NR }')"
printf '## load average after: %s\n' "$(cut -d' ' -f1-3 /proc/loadavg)"
