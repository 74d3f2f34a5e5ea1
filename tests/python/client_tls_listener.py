"""tests/python_bus.rs: the client's TLS against a TLS listener in this
script (Python's ssl with the test's certificates) that answers the Hello
with a Welcome, requiring a client certificate for mutual TLS: the right CA
and a client certificate join; a wrong CA and a missing client
certificate do not. argv: DIR (ca.pem, hub.pem, hub.key, client.pem,
client.key, wrong-ca.pem). Prints one line per case."""

import os
import socket
import ssl
import struct
import sys
import threading

import oberon
from oberon import messages as m
from oberon import wire

d = sys.argv[1]
p = lambda name: os.path.join(d, name)  # noqa: E731
server = ssl.SSLContext(ssl.PROTOCOL_TLS_SERVER)
server.load_cert_chain(p("hub.pem"), p("hub.key"))
server.load_verify_locations(p("ca.pem"))
server.verify_mode = ssl.CERT_REQUIRED
listener = socket.socket()
listener.bind(("127.0.0.1", 0))
listener.listen(8)
hub = f"127.0.0.1:{listener.getsockname()[1]}"
peers = []


def serve():
    while True:
        raw, _ = listener.accept()
        try:
            conn = server.wrap_socket(raw, server_side=True)
            peers.append(conn.getpeercert()["subject"])
            hello = conn.recv(65536)
            assert hello[6:10] == wire.MAGIC, hello
            conn.sendall(wire.frame(b"", wire.MAGIC + struct.pack("<H", wire.VERSION)
                                    + m.HelloReply__Welcome("tls listener", 1 << 20, 1000).bincode_serialize()))
            conn.recv(65536)
        except (OSError, ssl.SSLError):
            pass
        finally:
            raw.close()


threading.Thread(target=serve, daemon=True).start()


def attempt(case, **tls):
    try:
        client = oberon.connect("py-tls", hub, reconnect=False, timeout=3.0, **tls)
        print(f"{case}: joined (hub {client.session.welcome.hub_version})", flush=True)
        client.close()
    except oberon.OberonError as e:
        print(f"{case}: refused: {e}", flush=True)


attempt("mutual", tls_ca=p("ca.pem"), tls_cert=p("client.pem"), tls_key=p("client.key"))
attempt("wrong-ca", tls_ca=p("wrong-ca.pem"), tls_cert=p("client.pem"), tls_key=p("client.key"))
attempt("no-client-cert", tls_ca=p("ca.pem"))
print(f"peers: {peers}", flush=True)
