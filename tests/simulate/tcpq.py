"""tcpq.py -- the two other processes of the exoskeleton loop over LCM's
TCP queue provider (tcpq://), for tests/simulate/exo_tcpq.sh; no LCM
Python bindings needed (the wire formats are written out here).

  tcpq.py relay PORTFILE NCLIENTS SECONDS
      the hub that LCM's tcpq provider connects to (LCM ships it only in
      Java and .NET, TCPService): binds 127.0.0.1 on a free port, writes
      the port to PORTFILE, relays every published message to the clients
      whose subscription (a regular expression, as LCM's) matches its
      channel; exits when every client has left after NCLIENTS came, or
      after SECONDS.
  tcpq.py pd PORT KP KD TARGET_DEG COORD READYFILE SECONDS
      a PD controller: for each msk_state_t on MSK_STATE it publishes on
      MSK_TORQUE the msk_torque_t tau = KP (target - q) - KD qd of COORD,
      stamped with the state's time; writes READYFILE once subscribed;
      exits when the relay closes, or after SECONDS.

The tcpq protocol (LCM's lcm/lcm_tcpq.c): the client sends the magic
0x287617fb and the version 0x0100, the server answers 0x287617fa and its
version; then big-endian uint32 words: 1 (publish) channel-length channel
data-length data, 2 (subscribe) / 3 (unsubscribe) channel-length channel;
the server sends 1 channel-length channel data-length data.  The LCM
messages (share/lcm/*.lcm) are lcm-gen's encoding: the type's 64-bit
fingerprint, then the fields big-endian, strings as int32 length (with the
NUL) then the bytes and the NUL."""
import re
import select
import socket
import struct
import sys
import time

MAGIC_SERVER, MAGIC_CLIENT, VERSION = 0x287617FA, 0x287617FB, 0x0100
# lcm-gen's base hashes (build/gen/msk_*_t.c), as published: rotated left by one
STATE_HASH, TORQUE_HASH = 0x0B67F6876571ED05, 0x2CDC56F6BCA56290


def fingerprint(h):
    return ((h << 1) & 0xFFFFFFFFFFFFFFFF) | (h >> 63)


def recv_fully(s, n):
    b = b""
    while len(b) < n:
        c = s.recv(n - len(b))
        if not c:
            raise EOFError
        b += c
        # LCM's client writes a message in five small send()s without
        # TCP_NODELAY: with the receiver's delayed ACK, Nagle holds each
        # message ~40 ms; acknowledging at once keeps the loop at its speed
        if hasattr(socket, "TCP_QUICKACK"):
            s.setsockopt(socket.IPPROTO_TCP, socket.TCP_QUICKACK, 1)
    return b


def u32(s):
    return struct.unpack(">I", recv_fully(s, 4))[0]


def relay(portfile, nclients, seconds):
    srv = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    srv.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    srv.bind(("127.0.0.1", 0))
    srv.listen(8)
    with open(portfile + ".tmp", "w") as f:
        f.write("%d\n" % srv.getsockname()[1])
    import os
    os.rename(portfile + ".tmp", portfile)
    clients = {}            # socket -> list of compiled subscriptions
    seen, end = 0, time.time() + seconds
    while time.time() < end and (seen < nclients or clients):
        r, _, _ = select.select([srv] + list(clients), [], [], 0.2)
        for s in r:
            if s is srv:
                c, _ = srv.accept()
                c.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
                try:
                    if u32(c) != MAGIC_CLIENT:
                        c.close()
                        continue
                    u32(c)
                    c.sendall(struct.pack(">II", MAGIC_SERVER, VERSION))
                except (EOFError, OSError):
                    c.close()
                    continue
                clients[c] = []
                seen += 1
                continue
            try:
                kind = u32(s)
                ch = recv_fully(s, u32(s)).decode()
                if kind == 1:
                    data = recv_fully(s, u32(s))
                    msg = struct.pack(">II", 1, len(ch)) + ch.encode() + struct.pack(">I", len(data)) + data
                    for c, subs in list(clients.items()):
                        if any(p.fullmatch(ch) for p in subs):
                            try:
                                c.sendall(msg)
                            except OSError:
                                c.close()
                                del clients[c]
                elif kind == 2:
                    clients[s].append(re.compile(ch))
                elif kind == 3:
                    clients[s] = [p for p in clients[s] if p.pattern != ch]
                else:
                    raise EOFError
            except (EOFError, OSError, UnicodeDecodeError, re.error):
                s.close()
                clients.pop(s, None)
    return 0


def lcm_string(b, o):
    n = struct.unpack_from(">i", b, o)[0]
    return b[o + 4:o + 4 + n - 1].decode(), o + 4 + n


def pd(port, kp, kd, target, coord, ready, seconds):
    s = socket.create_connection(("127.0.0.1", port), timeout=seconds)
    s.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
    s.sendall(struct.pack(">II", MAGIC_CLIENT, VERSION))
    if u32(s) != MAGIC_SERVER:
        print("tcpq.py pd: not an LCM tcpq server", file=sys.stderr)
        return 1
    u32(s)
    s.sendall(struct.pack(">II", 2, len("MSK_STATE")) + b"MSK_STATE")
    open(ready, "w").close()
    end, n = time.time() + seconds, 0
    while time.time() < end:
        try:
            u32(s)
            ch = recv_fully(s, u32(s)).decode()
            b = recv_fully(s, u32(s))
        except (EOFError, OSError):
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
        s.sendall(struct.pack(">II", 1, len("MSK_TORQUE")) + b"MSK_TORQUE" + struct.pack(">I", len(m)) + m)
        n += 1
    s.close()
    print("tcpq.py pd: answered %d states" % n, file=sys.stderr)
    return 0


if __name__ == "__main__":
    a = sys.argv
    if len(a) == 5 and a[1] == "relay":
        sys.exit(relay(a[2], int(a[3]), float(a[4])))
    if len(a) == 9 and a[1] == "pd":
        sys.exit(pd(int(a[2]), float(a[3]), float(a[4]), float(a[5]) * 3.141592653589793 / 180, a[6], a[7], float(a[8])))
    print(__doc__, file=sys.stderr)
    sys.exit(2)
