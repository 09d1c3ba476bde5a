# SPDX-License-Identifier: BSD-2-Clause
"""tcpq.py -- the PD controller of the exoskeleton loop over LCM's TCP
queue provider (tcpq://), for tests/simulate/exo_tcpq.sh; no LCM Python
bindings needed (the hub and the tcpq protocol are tests/tcpq_hub.py's, the
LCM encoding of the two messages is written out here).

  tcpq.py pd PORT KP KD TARGET_DEG COORD READYFILE SECONDS
      for each msk_state_t on MSK_STATE it publishes on MSK_TORQUE the
      msk_torque_t tau = KP (target - q) - KD qd of COORD, stamped with the
      state's time; writes READYFILE once subscribed; exits when the hub
      closes, or after SECONDS.

The LCM messages (share/lcm/*.lcm) are lcm-gen's encoding: the type's
64-bit fingerprint, then the fields big-endian, strings as int32 length
(with the NUL) then the bytes and the NUL."""
import os
import struct
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import tcpq_hub  # noqa: E402

# lcm-gen's base hashes (build/gen/msk_*_t.c), as published: rotated left by one
STATE_HASH, TORQUE_HASH = 0x0B67F6876571ED05, 0x2CDC56F6BCA56290


def fingerprint(h):
    return ((h << 1) & 0xFFFFFFFFFFFFFFFF) | (h >> 63)


def lcm_string(b, o):
    n = struct.unpack_from(">i", b, o)[0]
    return b[o + 4:o + 4 + n - 1].decode(), o + 4 + n


def pd(port, kp, kd, target, coord, ready, seconds):
    try:
        s = tcpq_hub.connect(port, seconds)
    except (ValueError, OSError, EOFError) as e:
        print("tcpq.py pd: %s" % e, file=sys.stderr)
        return 1
    tcpq_hub.subscribe(s, "MSK_STATE")
    open(ready, "w").close()
    end, n = time.time() + seconds, 0
    while time.time() < end:
        try:
            ch, b = tcpq_hub.receive(s)
        except (EOFError, OSError, ValueError):
            break
        if ch != "MSK_STATE":
            continue
        if struct.unpack_from(">Q", b, 0)[0] != fingerprint(STATE_HASH):
            print("tcpq.py pd: MSK_STATE is not an msk_state_t", file=sys.stderr)
            return 1
        t = struct.unpack_from(">d", b, 16)[0]
        nq = struct.unpack_from(">i", b, 24)[0]
        o, names = 28, []
        for _ in range(nq):
            nm, o = lcm_string(b, o)
            names.append(nm)
        q = struct.unpack_from(">%dd" % nq, b, o)
        qd = struct.unpack_from(">%dd" % nq, b, o + 8 * nq)
        if coord not in names:
            print("tcpq.py pd: no %s in the state" % coord, file=sys.stderr)
            return 1
        i = names.index(coord)
        tau = kp * (target - q[i]) - kd * qd[i]
        c = coord.encode() + b"\0"
        m = struct.pack(">Qqdi", fingerprint(TORQUE_HASH), 0, t, 1) + struct.pack(">i", len(c)) + c + struct.pack(">d", tau)
        tcpq_hub.publish(s, "MSK_TORQUE", m)
        n += 1
    s.close()
    print("tcpq.py pd: answered %d states" % n, file=sys.stderr)
    return 0


if __name__ == "__main__":
    a = sys.argv
    if len(a) == 9 and a[1] == "pd":
        sys.exit(pd(int(a[2]), float(a[3]), float(a[4]), float(a[5]) * 3.141592653589793 / 180, a[6], a[7], float(a[8])))
    print(__doc__, file=sys.stderr)
    sys.exit(2)
