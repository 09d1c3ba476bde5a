# SPDX-License-Identifier: BSD-2-Clause
"""tcpq_hub.py -- the hub of LCM's tcpq:// provider, and the protocol's one
description for the tests' and benches' Python processes (standard library
only).  LCM's C library needs this hub to connect to but ships one only in
Java and .NET (lcm.lcm.TCPService).

  python3 tcpq_hub.py [-n NCLIENTS] [-l LATFILE] PORTFILE SECONDS
      binds 127.0.0.1 on a port the system chooses and writes it to
      PORTFILE (once listening, by rename: a reader never sees half of
      it); relays every publication to each client with a subscription
      (a regular expression matched against the whole channel, as LCM's)
      that matches its channel.  Ends after SECONDS, on SIGTERM, or, with
      -n, once every client has left after NCLIENTS came.  With -l, on
      its end LATFILE gets, one a line, each publication's receipt time
      minus its utime field (us; msk's messages carry an 8-byte
      fingerprint, then utime): the publisher-to-hub part of a latency.

Imported (sys.path), it gives the clients' side: connect(), subscribe(),
publish(), receive() (tests/simulate/tcpq.py's controller uses them).

The protocol (LCM's lcm/lcm_tcpq.c): the client sends the magic 0x287617fb
and the version 0x0100, the server answers 0x287617fa and its version; then
big-endian uint32 words: 1 (publish) channel-length channel data-length
data, 2 (subscribe) / 3 (unsubscribe) channel-length channel; the server
sends 1 channel-length channel data-length data."""
import os
import re
import select
import signal
import socket
import struct
import sys
import time

MAGIC_SERVER, MAGIC_CLIENT, VERSION = 0x287617FA, 0x287617FB, 0x0100
PUBLISH, SUBSCRIBE, UNSUBSCRIBE = 1, 2, 3
PEER_TIMEOUT = 5.0      # s a peer may take to finish a message it began


def recv_fully(s, n):
    b = b""
    while len(b) < n:
        c = s.recv(n - len(b))
        if not c:
            raise EOFError
        b += c
        # LCM's client writes a message in five small send()s without
        # TCP_NODELAY: with the receiver's delayed ACK, Nagle holds each
        # message ~40 ms; acknowledging at once keeps a loop at its speed
        if hasattr(socket, "TCP_QUICKACK"):
            s.setsockopt(socket.IPPROTO_TCP, socket.TCP_QUICKACK, 1)
    return b


def u32(s):
    return struct.unpack(">I", recv_fully(s, 4))[0]


def frame(kind, chan, data=None):
    """One client or server message: kind, channel, and data if publishing."""
    c = chan.encode()
    m = struct.pack(">II", kind, len(c)) + c
    return m if data is None else m + struct.pack(">I", len(data)) + data


# ---- the clients' side

def connect(port, timeout):
    """A tcpq client connection to the hub at 127.0.0.1:PORT, handshake done."""
    s = socket.create_connection(("127.0.0.1", port), timeout=timeout)
    s.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
    s.sendall(struct.pack(">II", MAGIC_CLIENT, VERSION))
    if u32(s) != MAGIC_SERVER:
        s.close()
        raise ValueError("not an LCM tcpq server on port %d" % port)
    u32(s)
    return s


def subscribe(s, pattern):
    s.sendall(frame(SUBSCRIBE, pattern))


def publish(s, chan, data):
    s.sendall(frame(PUBLISH, chan, data))


def receive(s):
    """The next message from the hub: (channel, data); EOFError when it closed."""
    if u32(s) != PUBLISH:
        raise ValueError("tcpq: unknown message type from the hub")
    chan = recv_fully(s, u32(s)).decode()
    return chan, recv_fully(s, u32(s))


# ---- the hub

def hub(portfile, seconds, nclients=None, latfile=None):
    srv = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    srv.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    srv.bind(("127.0.0.1", 0))
    srv.listen(16)
    with open(portfile + ".tmp", "w") as f:
        f.write("%d\n" % srv.getsockname()[1])
    os.rename(portfile + ".tmp", portfile)
    stop = []
    signal.signal(signal.SIGTERM, lambda *a: stop.append(1))
    clients = {}            # socket -> list of compiled subscriptions
    lat = []                # receipt time - the message's utime (us)
    seen, end = 0, time.time() + seconds

    def drop(c):
        c.close()
        clients.pop(c, None)

    while time.time() < end and not stop and (nclients is None or seen < nclients or clients):
        try:
            r, _, _ = select.select([srv] + list(clients), [], [], 0.2)
        except InterruptedError:
            continue
        for s in r:
            if s is srv:
                c, _ = srv.accept()
                c.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
                c.settimeout(PEER_TIMEOUT)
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
            if s not in clients:        # dropped while sending to it this round
                continue
            try:
                kind = u32(s)
                ch = recv_fully(s, u32(s)).decode()
                if kind == PUBLISH:
                    data = recv_fully(s, u32(s))
                    if latfile is not None and len(data) >= 16 and len(lat) < 1000000:
                        lat.append(time.time() * 1e6 - struct.unpack(">q", data[8:16])[0])
                    msg = frame(PUBLISH, ch, data)
                    for c, subs in list(clients.items()):
                        if any(p.fullmatch(ch) for p in subs):
                            try:
                                c.sendall(msg)
                            except OSError:
                                drop(c)
                elif kind == SUBSCRIBE:
                    clients[s].append(re.compile(ch))
                elif kind == UNSUBSCRIBE:
                    clients[s] = [p for p in clients[s] if p.pattern != ch]
                else:
                    raise EOFError
            except (EOFError, OSError, UnicodeDecodeError, re.error):
                drop(s)
    for c in list(clients):
        drop(c)
    srv.close()
    if latfile is not None:
        with open(latfile + ".tmp", "w") as f:
            f.write("".join("%.1f\n" % x for x in lat))
        os.rename(latfile + ".tmp", latfile)
    return 0


def main(argv):
    import getopt
    try:
        opts, args = getopt.getopt(argv, "n:l:h")
        o = dict(opts)
        if "-h" in o:
            print(__doc__)
            return 0
        if len(args) != 2:
            raise getopt.GetoptError("PORTFILE SECONDS")
        n = int(o["-n"]) if "-n" in o else None
        sec = float(args[1])
    except (getopt.GetoptError, ValueError) as e:
        print("tcpq_hub.py: %s\nusage: tcpq_hub.py [-n NCLIENTS] [-l LATFILE] PORTFILE SECONDS" % e, file=sys.stderr)
        return 2
    return hub(args[0], sec, n, o.get("-l"))


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
