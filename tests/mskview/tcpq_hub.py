# tcpq_hub.py PORTFILE SECONDS -- the hub of LCM's tcpq:// provider (the
# relay that LCM ships only in Java, lcm.lcm.TCPService), standard library
# only, on 127.0.0.1: every client's publications go to every client that
# subscribed to a matching channel (a regular expression, as LCM's).  The
# port it listens on (chosen by the system) is written to PORTFILE; it exits
# after SECONDS.  For tests and benches of LCM between processes without
# multicast (lcm_tcpq.c: magic words, then type, length-prefixed channel and
# payload, big-endian).  On exit PORTFILE.lat gets, per publication, its
# receipt time minus its utime field (us): the publisher-to-hub part of a
# latency.
import re, socket, struct, sys, threading, time

MAGIC_SERVER, MAGIC_CLIENT, VERSION = 0x287617fa, 0x287617fb, 0x0100
PUBLISH, SUBSCRIBE, UNSUBSCRIBE = 1, 2, 3
lock = threading.Lock()
clients = {}          # socket -> list of compiled channel patterns
lat = []              # receipt time - the message's utime (us), msk_state_t and the like


def recv_all(s, n):
    b = b""
    while len(b) < n:
        c = s.recv(n - len(b))
        if not c:
            raise EOFError
        b += c
    return b


def u32(s):
    return struct.unpack(">I", recv_all(s, 4))[0]


def serve(s):
    try:
        if u32(s) != MAGIC_CLIENT:
            return
        u32(s)
        s.sendall(struct.pack(">II", MAGIC_SERVER, VERSION))
        with lock:
            clients[s] = []
        while True:
            kind = u32(s)
            chan = recv_all(s, u32(s)).decode()
            if kind == PUBLISH:
                data = recv_all(s, u32(s))
                if len(data) >= 16 and len(lat) < 1000000:
                    # msk's messages: an 8-byte fingerprint, then utime (us, big-endian)
                    lat.append(time.time() * 1e6 - struct.unpack(">q", data[8:16])[0])
                msg = struct.pack(">II", PUBLISH, len(chan)) + chan.encode() + struct.pack(">I", len(data)) + data
                with lock:
                    to = [c for c, pats in clients.items() if any(p.fullmatch(chan) for p in pats)]
                for c in to:
                    try:
                        c.sendall(msg)
                    except OSError:
                        pass
            elif kind == SUBSCRIBE:
                with lock:
                    clients[s].append(re.compile(chan))
            elif kind == UNSUBSCRIBE:
                with lock:
                    clients[s] = [p for p in clients[s] if p.pattern != chan]
            else:
                return
    except (EOFError, OSError):
        pass
    finally:
        with lock:
            clients.pop(s, None)
        s.close()


def main():
    srv = socket.socket()
    srv.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    srv.bind(("127.0.0.1", 0))
    srv.listen(16)
    srv.settimeout(0.2)
    with open(sys.argv[1] + ".tmp", "w") as f:
        f.write("%d\n" % srv.getsockname()[1])
    import os
    os.rename(sys.argv[1] + ".tmp", sys.argv[1])
    end = time.time() + float(sys.argv[2])
    stop = []
    import signal
    signal.signal(signal.SIGTERM, lambda *a: stop.append(1))   # ends the loop: the .lat file is written
    while time.time() < end and not stop:
        try:
            c, _ = srv.accept()
        except socket.timeout:
            continue
        c.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        threading.Thread(target=serve, args=(c,), daemon=True).start()
    with lock:
        with open(sys.argv[1] + ".lat", "w") as f:
            f.write("".join("%.1f\n" % x for x in lat))


if __name__ == "__main__":
    main()
