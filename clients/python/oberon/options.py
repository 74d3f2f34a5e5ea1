"""How to reach the hub: address, name, token, TLS, replay; from
arguments or from the launcher's environment (OBERON_HUB, OBERON_NAME,
OBERON_TOKEN_FILE, OBERON_TLS_CA, OBERON_TLS_CERT, OBERON_TLS_KEY)."""

import dataclasses
import os
import socket
import ssl
import typing

from .errors import OberonError

DEFAULT_HUB = "127.0.0.1:7500"


@dataclasses.dataclass
class Options:
    name: str
    hub: str = DEFAULT_HUB
    token: typing.Optional[str] = None
    tls_ca: typing.Optional[str] = None  # CA file: TLS from the first byte
    tls_cert: typing.Optional[str] = None  # client certificate for mutual TLS
    tls_key: typing.Optional[str] = None
    replay: bool = False  # ask to send under other processes' names (the hub decides)
    version: str = "oberon-python 0.1.0"
    queue_frames: int = 8192
    queue_bytes: int = 16 * 1024 * 1024
    drop_newest: bool = False
    reconnect: bool = True
    timeout: float = 5.0  # connect, handshake, and hub silence before reconnecting
    recv_buffer: typing.Optional[int] = None  # SO_RCVBUF in bytes (None: the kernel's autotuning)

    @classmethod
    def from_env(cls, name=None, hub=None, **overrides) -> "Options":
        """Options from the launcher's environment, arguments first."""
        env = os.environ
        name = name or env.get("OBERON_NAME")
        if not name:
            raise OberonError("no process name: pass name= or set OBERON_NAME")
        token = overrides.pop("token", None)
        token_file = overrides.pop("token_file", None) or env.get("OBERON_TOKEN_FILE")
        if token is None and token_file:
            token = read_token(token_file)
        return cls(
            name=name,
            hub=hub or env.get("OBERON_HUB") or DEFAULT_HUB,
            token=token,
            tls_ca=overrides.pop("tls_ca", None) or env.get("OBERON_TLS_CA") or None,
            tls_cert=overrides.pop("tls_cert", None) or env.get("OBERON_TLS_CERT") or None,
            tls_key=overrides.pop("tls_key", None) or env.get("OBERON_TLS_KEY") or None,
            **overrides,
        )

    def address(self) -> typing.Tuple[str, int]:
        host, sep, port = self.hub.rpartition(":")
        if not sep or not port.isdigit() or not host:
            raise OberonError(f"hub address {self.hub!r} is not HOST:PORT")
        return host.strip("[]"), int(port)

    def socket(self) -> "socket.socket":
        """A TCP socket for the hub, with TCP_NODELAY and the receive buffer asked for."""
        host, port = self.address()
        family = socket.AF_INET6 if ":" in host else socket.AF_INET
        sock = socket.socket(family, socket.SOCK_STREAM)
        sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        if self.recv_buffer:
            sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, self.recv_buffer)
        return sock

    def ssl_context(self) -> typing.Optional[ssl.SSLContext]:
        """TLS when a CA is given: the hub's certificate must chain to it and
        name the hub's host; a client certificate when one is given."""
        if not self.tls_ca:
            if self.tls_cert or self.tls_key:
                raise OberonError("a TLS client certificate needs the hub's CA (tls_ca / OBERON_TLS_CA)")
            return None
        try:
            context = ssl.create_default_context(cafile=self.tls_ca)
            if self.tls_cert:
                context.load_cert_chain(self.tls_cert, self.tls_key)
        except (OSError, ssl.SSLError) as e:
            raise OberonError(f"TLS files (ca {self.tls_ca}, cert {self.tls_cert}, key {self.tls_key}): {e}") from None
        return context


def read_token(path: str) -> str:
    try:
        with open(path) as f:
            token = f.read().strip()
    except OSError as e:
        raise OberonError(f"cannot read token file {path}: {e.strerror}") from None
    if not token:
        raise OberonError(f"token file {path} is empty")
    return token
