#!/bin/sh
# deps.sh -- install the Debian packages msk needs, only those missing.
# Run by `make`, `make check` and `make report` before anything else; it does
# nothing (and needs no network) when everything is present.
set -u
PKGS="build-essential pkg-config libode-dev libeigen3-dev libnlopt-dev libccd-dev \
liblcm-dev liblcm-bin libglib2.0-dev libsuitesparse-dev libxml2-dev gnuplot-nox gawk"
# the viewer (mskview): three.js for its page, libmicrohttpd for its live
# server, headless Chromium for its still images and browser tests
PKGS="$PKGS libjs-three libmicrohttpd-dev chromium-headless-shell"
missing=""
for p in $PKGS; do
	s=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null)
	case "$s" in *"install ok installed"*) ;; *) missing="$missing $p" ;; esac
done
if [ -n "$missing" ]; then
	echo "deps: installing:$missing" >&2
	if [ "$(id -u)" -eq 0 ]; then SUDO=""; else SUDO="sudo"; fi
	export DEBIAN_FRONTEND=noninteractive
	$SUDO apt-get update -q >&2 || exit 1
	# shellcheck disable=SC2086
	$SUDO apt-get install -y -q --no-install-recommends $missing >&2 || exit 1
fi
prec=$(pkg-config --variable=precision ode 2>/dev/null)
if [ "$prec" != "dDOUBLE" ]; then
	echo "deps: ODE must be built in double precision (pkg-config says '$prec')" >&2
	exit 1
fi
exit 0
