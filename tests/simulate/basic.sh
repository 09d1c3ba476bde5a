# SPDX-License-Identifier: BSD-2-Clause
# simulate: streaming table in/out, column selection, .sto output, LCM output,
# and the numbers of a short run against its own physics (activation dynamics).
. "$TESTDIR/../lib.sh"
# excitation table: hip flexors of the right leg on, every other muscle 0 (-z)
printf '# time[s]\tpsoas_r.excitation\tiliacus_r.excitation[1]\n0\t1\t1\n0.2\t1\t1\n' > exc.tsv
simulate -z -d 0.05 -s time,hip_flexion_r,psoas_r < exc.tsv > out.tsv 2> err.txt || die "simulate failed: $(cat err.txt)"
grep -q '^# time\[s\]	hip_flexion_r\[deg\]	hip_flexion_r.speed\[deg/s\]	hip_flexion_r.accel\[deg/s^2\]	psoas_r.excitation	psoas_r.activation	psoas_r.fibre_length\[cm\]	psoas_r.mtu_length\[cm\]	psoas_r.force\[N\]$' out.tsv \
	|| die "header: $(grep '^# ' out.tsv)"
pass "header names columns with units"
n=$(grep -vc '^#' out.tsv)
[ "$n" -eq 5 ] || die "rows: $n, want 5 (t = 0 .. 0.2 every 0.05)"
pass "one row every 0.05 s from 0 to 0.2 s"
# activation starts at the first excitation (1) and stays there
near "$(col out.tsv psoas_r.activation | tail -1)" 1 1e-9 "psoas activation held at 1"
# the run against its earlier verified output (golden_basic.tsv, stated tolerances)
gold() { awk -F'\t' -v n="$1" '$1 == n { print $2, $3 }' "$TESTDIR/golden_basic.tsv"; }
set -- $(gold hip_flexion_r.t0.2); near "$(col out.tsv hip_flexion_r | tail -1)" "$1" "$2" "hip flexion at 0.2 s = golden (deg)"
set -- $(gold hip_flexion_r.speed.t0.2); near "$(col out.tsv hip_flexion_r.speed | tail -1)" "$1" "$2" "hip flexion speed at 0.2 s = golden (deg/s)"
set -- $(gold psoas_r.force.t0.2); near "$(col out.tsv psoas_r.force | tail -1)" "$1" "$2" "psoas tendon force at 0.2 s = golden (N)"
# the speed column is the derivative of the angle: the backward difference of
# the angle over each 1 ms step equals the step's speed (semi-implicit
# Euler: q_n = q_n-1 + h qd_n) to within 0.05 deg/s; a speed half a step off
# would be h |qdd| / 2 away (over 1 deg/s here)
simulate -z -d 0.001 -s time,hip_flexion_r < exc.tsv > fine.tsv || die "simulate -d 0.001"
set -- $(awk '!/^#/ { n++; t[n] = $1; q[n] = $2; v[n] = $3; a[n] = $4 }
	END { for (i = 2; i <= n; i++) { d = (q[i] - q[i-1]) / (t[i] - t[i-1]) - v[i]; if (d < 0) d = -d; if (d > m) m = d
		A = a[i] < 0 ? -a[i] : a[i]; if (A > M) M = A }
	      printf "%.6g %.6g\n", m, 0.0005 * M }' fine.tsv)
near "$1" 0 0.05 "speed = backward difference of the angle over every step (max |diff| deg/s; half a step off would be $2)"
awk -v a="$2" 'BEGIN { exit !(a > 0.5) }' || die "the check needs a motion with acceleration (h |qdd| / 2 = $2)"
# .sto output, atomically
simulate -z -d 0.05 -s time,knee_angle_r -o run.sto < exc.tsv 2> err.txt || die "sto: $(cat err.txt)"
grep -q '^inDegrees=yes' run.sto || die "run.sto lacks inDegrees=yes"
grep -q '^endheader' run.sto || die "run.sto lacks endheader"
pass ".sto output for OpenSim (inDegrees=yes)"
simulate -z -d 0.05 -s time,knee_angle_r -o run.tsv < exc.tsv 2> err.txt || die "tsv: $(cat err.txt)"
[ "$(grep -vc '^#' run.tsv)" -eq 5 ] || die "run.tsv rows"
ls | grep -q 'tmp' && die "temporary file left: $(ls)"
pass "-o FILE.tsv written atomically"
# rigid tendons: force = psoas tendon force is positive and finite
simulate -T -z -d 0.1 -s time,psoas_r.force < exc.tsv > rig.tsv 2> err.txt || die "-r: $(cat err.txt)"
set -- $(gold psoas_r.force.rigid.t0.2); near "$(col rig.tsv psoas_r.force | tail -1)" "$1" "$2" "rigid tendons: psoas force at 0.2 s = golden (N)"
# LCM output to a log file
simulate -z -d 0.05 -s time -L "file://$PWD/state.lcmlog?mode=w" < exc.tsv > /dev/null 2> err.txt || die "-L: $(cat err.txt)"
simulate -z -d 0.05 -s time,hip_flexion_r < exc.tsv > lcmrun.tsv || die "the same run as a table"
# decode the log (LCM log events; msk_state_t as share/lcm/msk_state_t.lcm,
# big-endian) and compare every message with the table's rows
if command -v python3 > /dev/null 2>&1; then
	python3 - state.lcmlog lcmrun.tsv > lcm.txt 2>&1 <<'PY' || die "LCM log: $(cat lcm.txt)"
import math, struct, sys
raw = open(sys.argv[1], 'rb').read()
rows = [l.split('\t') for l in open(sys.argv[2]) if not l.startswith('#')]
i, msgs = 0, []
while i < len(raw):
    sync, num, ts, clen, dlen = struct.unpack('>IqqII', raw[i:i + 28])
    assert sync == 0xEDA1DA01, 'bad sync word'
    ch = raw[i + 28:i + 28 + clen].decode(); d = raw[i + 28 + clen:i + 28 + clen + dlen]; i += 28 + clen + dlen
    assert ch == 'MSK_STATE', 'channel ' + ch
    p = 8                                   # fingerprint
    utime, t, nq = struct.unpack('>qdi', d[p:p + 20]); p += 20
    names = []
    for k in range(nq):
        n, = struct.unpack('>i', d[p:p + 4]); names.append(d[p + 4:p + 4 + n - 1].decode()); p += 4 + n
    q = struct.unpack('>%dd' % nq, d[p:p + 8 * nq]); p += 8 * nq
    qd = struct.unpack('>%dd' % nq, d[p:p + 8 * nq]); p += 8 * nq
    nm, = struct.unpack('>i', d[p:p + 4]); p += 4
    mus = []
    for k in range(nm):
        n, = struct.unpack('>i', d[p:p + 4]); mus.append(d[p + 4:p + 4 + n - 1].decode()); p += 4 + n
    act = struct.unpack('>%dd' % nm, d[p:p + 8 * nm]); p += 8 * nm
    frc = struct.unpack('>%dd' % nm, d[p:p + 8 * nm]); p += 8 * nm
    assert p == len(d), 'message length'
    msgs.append((t, dict(zip(names, q)), dict(zip(names, qd)), dict(zip(mus, act))))
assert len(msgs) == len(rows), '%d messages, %d rows' % (len(msgs), len(rows))
for (t, q, qd, a), r in zip(msgs, rows):
    assert abs(t - float(r[0])) < 1e-12, 'time %g vs %s' % (t, r[0])
    assert abs(q['hip_flexion_r'] * 180 / math.pi - float(r[1])) < 1e-7, 'q at %g' % t
    assert abs(qd['hip_flexion_r'] * 180 / math.pi - float(r[2])) < 1e-6, 'qd at %g' % t
    assert abs(a['psoas_r'] - 1) < 1e-9 and 'knee_angle_r' in q and len(a) == 88, 'muscles at %g' % t
print(len(msgs))
PY
	pass "-L publishes msk_state_t: the log decodes to $(cat lcm.txt) messages equal to the table's rows"
else
	[ -s state.lcmlog ] || die "no LCM log written"
	echo "# no python3: the LCM log is only checked to exist"
fi
# -t stops earlier than the input
simulate -z -t 0.1 -d 0.05 -s time < exc.tsv > short.tsv || die "-t"
[ "$(col short.tsv time | tail -1)" = "0.1" ] || die "-t 0.1 ends at $(col short.tsv time | tail -1)"
pass "-t END stops at END"
# initial posture
simulate -z -t 0 -s time,knee_angle_r[ -p knee_angle_r=30 < exc.tsv > p.tsv || die "-p"
near "$(col p.tsv knee_angle_r | head -1)" 30 1e-9 "-p knee_angle_r=30 starts there"
echo "1..$N_OK"
