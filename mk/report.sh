#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# report.sh -- the main job (`make report`), ready for cron: the default
# model, its summary and checks, then the paper's validations (mk/report.d/*.sh,
# text to stdout, tables and plots into report/), then the validation figures
# (mk/validate.sh) against their golden bounds (share/data/validation_golden.tsv)
# and against the previous run.  Each run also lands in a dated folder
# report/runs/YYYY-MM-DDTHHMMSSZ/ (the text, the figures, the comparisons, a
# copy of the tables and plots, an HTML index); report/latest points to it;
# report/report.log gets one line per run.  A lock (flock on report/.lock)
# keeps two runs from overlapping: the second exits 3 at once.
# Exit status: 0 all figures within their bounds; 1 a figure crossed its bound
# (or a step failed); 3 another report is running.
# Environment: MSK_BIN (required), MSK_SHAREDIR, MSK_REPORT_DIR [report],
# MSK_GOLDEN [share/data/validation_golden.tsv], MSK_REPORT_QUICK=1 (the
# summary and the validation figures only, without mk/report.d: seconds).
# Run from the project's root (paths mk/, share/ and report/ are relative).
set -eu
B=${MSK_BIN:?}
R=${MSK_REPORT_DIR:-report}
mkdir -p "$R/runs"
log() { printf '%s %s\n' "$(date -u +%Y-%m-%dT%H:%M:%SZ)" "$*" >> "$R/report.log"; }
if command -v flock > /dev/null 2>&1; then
	exec 9> "$R/.lock"
	if ! flock -n 9; then
		echo "report: another report is running (lock $R/.lock)" >&2
		log "skipped: another report is running"
		exit 3
	fi
fi
stamp=$(date -u +%Y-%m-%dT%H%M%SZ)
run=$R/runs/$stamp
prev=$(ls -d "$R"/runs/*/ 2> /dev/null | sed 's:/$::' | sort | tail -1 || :)
mkdir -p "$run"
log "start $stamp"
main() {
echo "== msk report: default model (share/models/default) =="
"$B/mkmodel" -s -n default | tee report/model-summary.tsv | awk -F'\t' '/^##/ { sub(/^## /, ""); print "  " $0 }'
echo
echo "== muscles (F0, optimal fibre length, tendon slack length): report/model-summary.tsv =="
awk -F'\t' '/^# / { sub(/^# /, ""); $0 = $0; } /^##/ { next } NR > 0 && ($2 == "r" || $1 ~ /muscle/) {
	printf "  %-14s %-5s %9s %9s %9s %15s %12s\n", $1, $2, $3, $4, $5, $6, $7 }' report/model-summary.tsv
for s in mk/report.d/*.sh; do
	[ -f "$s" ] && [ "${MSK_REPORT_QUICK:-0}" != 1 ] || continue
	echo
	sh "$s"
done
}
mkdir -p report
rc=0
main > "$run/report.txt" 2> "$run/stderr.txt" || rc=1
cat "$run/report.txt"
[ "$rc" -eq 0 ] || { echo "report: a step failed: $(tail -3 "$run/stderr.txt")" >&2; log "a report step failed"; }
# ---- validation figures: golden bounds and the previous run ----
echo
echo "== validation figures against their bounds (share/data/validation_golden.tsv) =="
if sh mk/validate.sh "$run/work" > "$run/figures.tsv" 2> "$run/validate.err"; then
	if sh mk/check-golden.sh "$run/figures.tsv" ${MSK_GOLDEN:+"$MSK_GOLDEN"} > "$run/bounds.txt"; then bounds=ok; else bounds=crossed; rc=1; fi
	sed 's/^/  /' "$run/bounds.txt"
else
	echo "  validate.sh failed: $(tail -3 "$run/validate.err")"; bounds=failed; rc=1
fi
rm -rf "$run/work"
if [ -n "$prev" ] && [ -f "$prev/figures.tsv" ]; then
	echo "== against the previous run ($(basename "$prev")) =="
	awk -F'\t' 'FNR == NR { p[$1] = $2; next }
		{ if (!($1 in p)) printf "  new      %-40s %s\n", $1, $2
		  else if (p[$1] != $2) printf "  changed  %-40s %s -> %s\n", $1, p[$1], $2; else same++ }
		END { printf "  %d figures unchanged\n", same }' "$prev/figures.tsv" "$run/figures.tsv" | tee "$run/previous.txt"
else
	echo "== no previous run to compare with ==" | tee "$run/previous.txt"
fi
# ---- the dated folder: tables, plots, HTML index ----
for d in report/*/; do
	case "$d" in "$R"/runs/|"$R"/latest/) continue ;; esac
	[ -d "$d" ] && cp -R "$d" "$run/" 2> /dev/null || :
done
cp report/*.tsv "$run/" 2> /dev/null || :
esc() { sed 's/&/\&amp;/g; s/</\&lt;/g; s/>/\&gt;/g'; }
{
	echo "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>msk report $stamp</title></head><body>"
	echo "<h1>msk report $stamp</h1>"
	echo "<p>Validation figures: <b>$bounds</b> (bounds: share/data/validation_golden.tsv)</p>"
	echo "<h2>Bounds</h2><pre>"; esc < "$run/bounds.txt" 2> /dev/null || :; echo "</pre>"
	echo "<h2>Against the previous run</h2><pre>"; esc < "$run/previous.txt"; echo "</pre>"
	echo "<h2>Plots</h2>"
	find "$run" -name '*.png' | sort | while read -r f; do
		r=${f#"$run"/}; echo "<p><a href=\"$r\">$r</a><br><img src=\"$r\" width=\"600\"></p>"
	done
	echo "<h2>Tables</h2><ul>"
	find "$run" -name '*.tsv' | sort | while read -r f; do r=${f#"$run"/}; echo "<li><a href=\"$r\">$r</a></li>"; done
	echo "</ul><h2>Report</h2><pre>"; esc < "$run/report.txt"; echo "</pre></body></html>"
} > "$run/index.html"
ln -sfn "runs/$stamp" "$R/latest"
log "end $stamp: figures $bounds, exit $rc"
echo
echo "report: $run/index.html (figures $bounds)"
exit "$rc"
