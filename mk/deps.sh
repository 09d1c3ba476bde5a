#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# deps.sh -- install the Debian packages msk needs, only those missing.
# Run by `make`, `make check` and `make report` before anything else (never
# by `make install`); it does nothing (and needs no network) when everything
# is present.  When another apt or dpkg holds the lock it waits for it, at
# most MSK_DEPS_WAIT seconds [300], then fails with a message.  Optional
# packages (gnuplot: the report's plots) that cannot be installed leave a
# message and the rest works without them.
set -u
# clang + libclang-rt-14-dev: libFuzzer for tests/fuzz (make fuzz, make check); no libccd:
# ODE links it itself and msk calls none of it (README)
PKGS="build-essential pkg-config clang libclang-rt-14-dev libode-dev libeigen3-dev libnlopt-dev \
liblcm-dev liblcm-bin libglib2.0-dev libsuitesparse-dev libxml2-dev gawk"
# the viewer (mskview): three.js for its page, libmicrohttpd for its live
# server, headless Chromium for its still images and browser tests
PKGS="$PKGS libjs-three libmicrohttpd-dev chromium-headless-shell"
# zlib: the page's path points are deflated (the browser inflates them)
PKGS="$PKGS zlib1g-dev"
# python3-venv: the FMU tests' FMPy venv (mk/fmpy.sh); curl: the viewer's live
# test; psmisc (fuser): the wait for another apt's dpkg lock
PKGS="$PKGS python3 python3-venv curl psmisc"
# GNU parallel: the many-core recipe of examples/experiments (tests/examples)
PKGS="$PKGS parallel"
# what one target needs beyond these (make check-slurm: the Slurm daemons)
PKGS="$PKGS ${MSK_DEPS_MORE:-}"
OPTIONAL="gnuplot-nox"
WAIT=${MSK_DEPS_WAIT:-300}
missing() {
	m=""
	for p in "$@"; do
		s=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null)
		case "$s" in *"install ok installed"*) ;; *) m="$m $p" ;; esac
	done
	echo "$m"
}
# the dpkg lock held by another process? (fuser, when psmisc is there;
# without it apt-get's own DPkg::Lock::Timeout below does the waiting)
locked() {
	command -v fuser > /dev/null 2>&1 || return 1
	for f in /var/lib/dpkg/lock-frontend /var/lib/dpkg/lock /var/lib/apt/lists/lock; do
		[ -e "$f" ] && fuser "$f" > /dev/null 2>&1 && return 0
	done
	return 1
}
wait_lock() {
	t=0
	while locked; do
		[ "$t" -eq 0 ] && echo "deps: another apt/dpkg holds the package lock; waiting up to $WAIT s" >&2
		if [ "$t" -ge "$WAIT" ]; then
			echo "deps: the dpkg lock is still held after $WAIT s; install by hand:$1" >&2
			return 1
		fi
		sleep 5; t=$((t + 5))
	done
	return 0
}
apt() {   # apt-get with a bounded wait on the lock (apt's own, besides ours)
	# shellcheck disable=SC2086
	$SUDO env DEBIAN_FRONTEND=noninteractive apt-get -o DPkg::Lock::Timeout="$WAIT" "$@" >&2
}
req=$(missing $PKGS)
opt=$(missing $OPTIONAL)
if [ -n "$req$opt" ]; then
	if [ "$(id -u)" -eq 0 ]; then SUDO=""; else SUDO="sudo"; fi
	echo "deps: installing:$req$opt" >&2
	if ! wait_lock "$req$opt"; then
		[ -n "$req" ] && exit 1
		echo "deps: going on without$opt (optional): the report has no plots" >&2
	else
		updated=0
		if [ -n "$req" ]; then
			apt update -q && updated=1 || exit 1
			# shellcheck disable=SC2086
			apt install -y -q --no-install-recommends $req || exit 1
		fi
		if [ -n "$opt" ]; then
			{ [ "$updated" -eq 1 ] || apt update -q; } &&
			# shellcheck disable=SC2086
			apt install -y -q --no-install-recommends $opt ||
				echo "deps: could not install$opt (optional): the report has no plots" >&2
		fi
	fi
fi
prec=$(pkg-config --variable=precision ode 2>/dev/null)
if [ "$prec" != "dDOUBLE" ]; then
	echo "deps: ODE must be built in double precision (pkg-config says '$prec')" >&2
	exit 1
fi
exit 0
