"""tests/python_bus.rs: fake hubs (plain sockets in this script) that
answer the Hello and then break the protocol, one way each; the client
must close the link with a ProtocolError naming what was wrong, or report
a refusal, and never decode past a frame. Prints "ok CASE: message"."""

import socket
import struct
import sys
import threading

import oberon
from oberon import messages as m
from oberon import wire


def welcome():
    return wire.frame(b"", wire.MAGIC + struct.pack("<H", wire.VERSION)
                      + m.HelloReply__Welcome("fake 1", 1 << 20, 1000).bincode_serialize())


def refused():
    return wire.frame(b"", wire.MAGIC + struct.pack("<H", wire.VERSION)
                      + m.HelloReply__Refused(m.RefuseReason__AuthFailed(), "wrong token").bincode_serialize())


CASES = {
    "length": (welcome(), struct.pack("<I", 1) + b"\x00"),
    "overrun": (welcome(), struct.pack("<IH", 4, 9) + b"\x00\x00"),
    "header": (welcome(), wire.frame(b"\x05\x00\x00", b"")),
    "control": (welcome(), wire.frame(b"", struct.pack("<I", 99))),
    "mid-frame": (welcome(), struct.pack("<IH", 40, 0) + b"\x03"),
    "refused": (refused(), b""),
}
EXPECT = {
    "length": "frame length 1 is under 2",
    "overrun": "header length 9 overruns a frame of 4 bytes",
    "header": "a message header (3 bytes) does not decode",
    "control": "a control frame (4 bytes) does not decode",
    "mid-frame": "the connection ended inside a frame",
    "refused": "AuthFailed: wrong token",
}


def serve(listener, reply, then):
    conn, _ = listener.accept()
    conn.recv(65536)  # the Hello
    conn.sendall(reply + then)
    if then:
        conn.shutdown(socket.SHUT_WR)
    threading.Event().wait(1.0)
    conn.close()


def main():
    for case, (reply, then) in CASES.items():
        listener = socket.socket()
        listener.bind(("127.0.0.1", 0))
        listener.listen(1)
        hub = f"127.0.0.1:{listener.getsockname()[1]}"
        threading.Thread(target=serve, args=(listener, reply, then), daemon=True).start()
        try:
            client = oberon.connect("victim", hub, reconnect=False, timeout=3.0)
            event = client.recv(timeout=5)
            print(f"FAILED {case}: got {event!r}, not an error")
            sys.exit(1)
        except (oberon.ProtocolError, oberon.Refused) as e:
            if EXPECT[case] not in str(e) or hub not in str(e):
                print(f"FAILED {case}: {e}")
                sys.exit(1)
            print(f"ok {case}: {e}")
        listener.close()


main()
