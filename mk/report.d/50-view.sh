#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# The paper's Fig. 15 run seen in the browser (mskview): its page
# (report/view/fig15.html, plays offline) and its final posture as an image
# (the paper's Fig. 15d) through headless Chromium when present.
B=${MSK_BIN:?}
d=report/view
mkdir -p "$d"
echo "== the model seen: Fig. 15 run (fesgen -g hip-flexion | simulate | mskview) =="
if ! "$B/fesgen" -g hip-flexion | "$B/simulate" -m default > "$d/fig15.tsv" 2> "$d/run.err"; then
	echo "  simulate failed: $(tail -1 "$d/run.err")"; exit 0
fi
if ! "$B/mskview" -m default -T "msk: Fig. 15 hip flexion by FES" -o "$d/fig15.html" "$d/fig15.tsv" 2> "$d/view.err"; then
	echo "  mskview failed: $(tail -1 "$d/view.err")"; exit 0
fi
echo "  page: $d/fig15.html ($(wc -c < "$d/fig15.html") bytes; open it in a browser)"
if "$B/mskview" -m default -i -1 -W 900x800 -o "$d/fig15d_final_posture.png" "$d/fig15.tsv" 2> "$d/view.err"; then
	echo "  final posture (Fig. 15d): $d/fig15d_final_posture.png"
else
	echo "  no image: $(tail -1 "$d/view.err")"
fi
