# SPDX-License-Identifier: BSD-2-Clause
# mk/deps.sh with stand-ins for dpkg-query, fuser, apt-get and sudo on PATH:
# nothing missing -> no apt at all; a required package missing while another
# process holds the dpkg lock -> a bounded wait, a message, exit 1 and no apt
# call; only the optional gnuplot missing under the lock -> exit 0 with a
# message; the lock free -> apt-get update + install of the missing ones,
# with apt's own lock timeout.
. "$TESTDIR/../lib.sh"
DEPS=$TESTDIR/../../mk/deps.sh
mkdir -p bin
cat > bin/dpkg-query <<'S'
#!/bin/sh
for p; do :; done
case " $MISSING " in *" $p "*) exit 1 ;; esac
printf 'install ok installed'
S
cat > bin/fuser <<'S'
#!/bin/sh
[ "$LOCKED" = 1 ] && case "$1" in /var/lib/dpkg/lock*) exit 0 ;; esac
exit 1
S
cat > bin/apt-get <<'S'
#!/bin/sh
echo "apt-get $*" >> "$APTLOG"
S
cat > bin/sudo <<'S'
#!/bin/sh
exec "$@"
S
chmod +x bin/*
export APTLOG=$PWD/apt.log PATH="$PWD/bin:$PATH" MSK_DEPS_WAIT=0
run() { rm -f apt.log; MISSING=$1 LOCKED=$2 sh "$DEPS" > out.txt 2> err.txt; echo $?; }
[ -e /var/lib/dpkg/lock ] || [ -e /var/lib/dpkg/lock-frontend ] || skip "no dpkg lock file on this machine"
[ "$(run '' 0)" -eq 0 ] && [ ! -e apt.log ] || die "nothing missing: apt ran or failed: $(cat err.txt)"
pass "nothing missing: exit 0, no apt"
[ "$(run 'libode-dev' 1)" -eq 1 ] || die "required missing under the lock: not exit 1"
grep -q 'the dpkg lock is still held after 0 s' err.txt && [ ! -e apt.log ] || die "lock: $(cat err.txt); $(cat apt.log 2>/dev/null)"
pass "a required package missing, the lock held: bounded wait, message, exit 1, no apt call"
[ "$(run 'gnuplot-nox' 1)" -eq 0 ] || die "optional missing under the lock: $(cat err.txt)"
grep -q 'going on without gnuplot-nox (optional)' err.txt && [ ! -e apt.log ] || die "optional: $(cat err.txt)"
pass "only the optional gnuplot missing, the lock held: exit 0 with a message"
[ "$(run 'libode-dev gnuplot-nox' 0)" -eq 0 ] || die "lock free: $(cat err.txt)"
grep -q 'apt-get -o DPkg::Lock::Timeout=0 update -q' apt.log && grep -q 'install -y -q --no-install-recommends libode-dev$' apt.log &&
	grep -q 'install -y -q --no-install-recommends gnuplot-nox$' apt.log || die "apt calls: $(cat apt.log)"
pass "the lock free: apt-get update and install of exactly the missing packages, with apt's lock timeout"
# make install never runs it
grep -A3 '^install:' "$TESTDIR/../../Makefile" | head -1 | grep -q 'deps' && die "make install depends on deps"
pass "make install does not depend on the dependency step"
