# Shared by the mskview tests: the headless browser, bounded in time.
# br_find: sets BR or skips (exit 77) when there is none
br_find() {
	BR=${MSK_CHROMIUM:-}
	[ -n "$BR" ] || BR=$(command -v chromium-headless-shell || command -v chromium || true)
	[ -n "$BR" ] && [ -x "$BR" ] || skip "no headless Chromium (chromium-headless-shell or chromium)"
}
# br URL OUT [ARGS...]: run the browser on URL (stdout to OUT, console to OUT.log)
br() {
	u=$1; o=$2; shift 2
	timeout 90 "$BR" --headless --no-sandbox --disable-gpu --use-gl=angle --use-angle=swiftshader \
		--enable-unsafe-swiftshader --disable-background-networking --disable-component-update \
		--disable-sync --no-first-run --hide-scrollbars --user-data-dir="$PWD/prof.$$" \
		--enable-logging=stderr --v=0 --window-size=800,600 "$@" "$u" > "$o" 2> "$o.log"
	rc=$?
	rm -rf "$PWD/prof.$$"
	return $rc
}
# status DOM -> the page's JSON status line
status() { grep -o '<pre id="status">[^<]*' "$1" | sed 's/^<pre id="status">//'; }
# vec JSON NAME KEY -> "x y z" of "NAME":[x,y,z] inside "KEY":{...}
vec() { printf '%s' "$1" | sed "s/.*\"$3\":{//" | grep -o "\"$2\":\[[^]]*\]" | head -1 | sed 's/.*\[//; s/\]//; s/,/ /g'; }
num() { printf '%s' "$1" | grep -o "\"$2\":[-0-9.e]*" | head -1 | sed 's/.*://'; }
