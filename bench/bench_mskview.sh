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
"$B/mskview" -v -l "file://$d/run.lcm?speed=1" -P $port -t 0 2> "$d/srv.txt" &
srv=$!
sleep 0.5
timeout 5 curl -s -N "http://127.0.0.1:$port/stream" > "$d/sse.txt" 2> /dev/null
wait $srv
echo "mskview live (1 kHz log at speed 1 -> 60 Hz): $(grep 'states received' "$d/srv.txt" | sed 's/^mskview: //')"
echo "  events to one client: $(grep -c '^data:' "$d/sse.txt")"
