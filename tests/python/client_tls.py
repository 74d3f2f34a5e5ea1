"""tests/python_bus.rs: the client over TLS. argv: HUB CA WRONG_CA."""

import sys

import oberon

hub, ca, wrong = sys.argv[1:4]
with oberon.connect("py-tls", hub, tls_ca=ca, reconnect=False) as client:
    client.barrier()
    print(f"right CA: joined {hub} (hub {client.session.welcome.hub_version})")
try:
    oberon.connect("py-tls-wrong", hub, tls_ca=wrong, reconnect=False)
    print("wrong CA: joined, which it must not")
    sys.exit(1)
except oberon.NotConnected as e:
    if "CERTIFICATE_VERIFY_FAILED" not in str(e):
        print(f"wrong CA: refused for another reason: {e}")
        sys.exit(1)
    print(f"wrong CA: refused: {e}")
