"""The blocking client: a reader thread answers the hub's pings, queues
what arrives and reconnects after the hub goes away (resubscribing);
`recv` hands out Message, Dropped and DeliveryError in the hub's order."""

import itertools
import socket
import threading
import time
import typing

from . import messages as m
from .errors import NotConnected, OberonError, ProtocolError, Refused
from .inbox import Inbox
from .options import Options
from .session import Session
from .wire import FrameReader

BACKOFF_START, BACKOFF_MAX = 0.05, 2.0


def open_link(options: Options, session: Session):
    """A connected, handshaken socket and the hub's Welcome."""
    host, port = options.address()
    raw = options.socket()
    try:
        raw.settimeout(options.timeout)
        raw.connect((host, port))
    except OSError as e:
        raw.close()
        raise NotConnected(f"cannot connect to the hub at {options.hub}: {e.strerror or e}") from None
    try:
        context = options.ssl_context()
        sock = context.wrap_socket(raw, server_hostname=host) if context else raw
        sock.sendall(session.hello())
        reader = FrameReader(session.peer)
        while (frame := reader.next()) is None:
            data = sock.recv(65536)
            if not data:
                raise NotConnected(f"the hub at {options.hub} closed the connection during the handshake")
            reader.feed(data)
        welcome = session.on_reply(*frame)
        reader.max_frame = int(welcome.max_frame) or reader.max_frame
        sock.settimeout(options.timeout)
        return sock, reader
    except (OSError, OberonError) as e:
        raw.close()
        if isinstance(e, OberonError):
            raise
        raise NotConnected(f"handshake with the hub at {options.hub}: {e}") from None


class Client:
    """`Client(Options(...))` or `Client.from_env()`; a context manager."""

    def __init__(self, options: Options):
        self.options = options
        self.session = Session(options)
        self.reconnects = 0
        self.inbox = Inbox(options.queue_frames)
        self._cond = threading.Condition()
        self._write_lock = threading.Lock()
        self._connected = threading.Event()
        self._closed = False
        self._pongs: typing.Dict[int, threading.Event] = {}
        self._nonces = itertools.count(1)
        self._sock, self._reader = open_link(options, self.session)
        self._connected.set()
        self._thread = threading.Thread(target=self._run, name=f"oberon-{options.name}", daemon=True)
        self._thread.start()

    @classmethod
    def from_env(cls, name=None, hub=None, **overrides) -> "Client":
        return cls(Options.from_env(name, hub, **overrides))

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    # ---- sending ----------------------------------------------------------

    def _write(self, data: bytes, wait: typing.Optional[float] = None) -> None:
        deadline = time.monotonic() + (self.options.timeout if wait is None else wait)
        while True:
            if self._closed:
                raise NotConnected(f"{self.options.name}: the client is closed")
            if self._connected.wait(max(0.0, deadline - time.monotonic())):
                with self._write_lock:
                    sock = self._sock
                    try:
                        sock.sendall(data)
                        return
                    except OSError:
                        self._drop_link(sock)
            if time.monotonic() >= deadline:
                raise NotConnected(f"the hub at {self.options.hub} is not reachable")

    def subscribe(self, name: str = "*", source: str = "*") -> int:
        """Adds a filter (name and source globs); returns its id. Kept across reconnects."""
        with self._write_lock:
            sub_id, frame = self.session.subscribe(name, source)
        self._write(frame)
        return sub_id

    def unsubscribe(self, sub_id: int) -> None:
        self._write(self.session.unsubscribe(sub_id))

    def publish(self, name: str, value, source: typing.Optional[str] = None) -> int:
        """Broadcasts `value` as `name`; returns its seq. `source` other than
        this client's name needs replay permission."""
        with self._write_lock:
            seq = self.session.seq
            frame = self.session.message(name, value, source=source)
        self._write(frame)
        return seq

    def send(self, dest: str, name: str, value) -> int:
        """Sends `value` as `name` point to point to the process `dest`."""
        with self._write_lock:
            seq = self.session.seq
            frame = self.session.message(name, value, dest=dest)
        self._write(frame)
        return seq

    def barrier(self, timeout: typing.Optional[float] = None) -> None:
        """Returns once the hub has handled everything sent before (its
        Pong follows them), so subscriptions are in force."""
        nonce = next(self._nonces)
        done = self._pongs[nonce] = threading.Event()
        try:
            self._write(self.session.ping(nonce))
            if not done.wait(self.options.timeout if timeout is None else timeout):
                raise NotConnected(f"the hub at {self.options.hub} did not answer a ping")
        finally:
            self._pongs.pop(nonce, None)

    # ---- receiving --------------------------------------------------------

    def recv(self, timeout: typing.Optional[float] = None):
        """The next Message, Dropped or DeliveryError; None after `timeout`
        seconds. Raises ProtocolError once when the hub broke the protocol
        (the link is then closed and, with reconnect, opened again)."""
        deadline = None if timeout is None else time.monotonic() + timeout
        with self._cond:
            while True:
                event = self.inbox.take()
                if event is not None:
                    return event
                if self._closed:
                    raise NotConnected(f"{self.options.name}: the client is closed")
                left = None if deadline is None else deadline - time.monotonic()
                if left is not None and left <= 0:
                    return None
                self._cond.wait(left)

    def __iter__(self):
        while True:
            event = self.recv()
            if event is not None:
                yield event

    @property
    def replay_granted(self):
        return self.session.replay_granted

    def close(self) -> None:
        self._closed = True
        self._connected.clear()
        with self._cond:
            self._cond.notify_all()
        try:
            self._sock.shutdown(socket.SHUT_RDWR)
        except OSError:
            pass
        self._sock.close()
        if self._thread is not threading.current_thread():
            self._thread.join(timeout=2)

    # ---- the reader thread -------------------------------------------------

    def _drop_link(self, sock) -> None:
        if self._sock is sock:
            self._connected.clear()
        try:
            sock.close()
        except OSError:
            pass

    def _push(self, event) -> None:
        with self._cond:
            self.inbox.push(event)
            self._cond.notify()

    def _fail(self, error: Exception) -> None:
        with self._cond:
            self.inbox.error = error
            self._cond.notify_all()

    def _run(self) -> None:
        while not self._closed:
            sock, reader = self._sock, self._reader
            try:
                self._read_until_gone(sock, reader)
            except ProtocolError as e:
                self._fail(e)
            except (OSError, OberonError):
                pass
            self._drop_link(sock)
            if self._closed or not self.options.reconnect:
                self._closed = True
                with self._cond:
                    self._cond.notify_all()
                return
            self._reconnect()

    def _read_until_gone(self, sock, reader) -> None:
        while not self._closed:
            while (frame := reader.next()) is not None:
                event, answer = self.session.on_frame(*frame)
                if answer is not None:
                    with self._write_lock:
                        sock.sendall(answer)
                if isinstance(event, m.Control__Pong):
                    waiter = self._pongs.get(int(event.nonce))
                    if waiter:
                        waiter.set()
                elif event is not None:
                    self._push(event)
            try:
                data = sock.recv(262144)
            except socket.timeout:
                raise NotConnected(f"the hub at {self.options.hub} was silent for {self.options.timeout} s") from None
            if not data:
                if reader.pending():
                    raise ProtocolError(f"{self.session.peer}: the connection ended inside a frame")
                return
            reader.feed(data)

    def _reconnect(self) -> None:
        delay = BACKOFF_START
        while not self._closed:
            time.sleep(delay)
            try:
                sock, reader = open_link(self.options, self.session)
            except Refused as e:
                self._fail(e)
            except (OberonError, OSError):
                pass
            else:
                with self._write_lock:
                    try:
                        for frame in self.session.resubscribe():
                            sock.sendall(frame)
                    except OSError:
                        sock.close()
                        continue
                    self._sock, self._reader = sock, reader
                    self.reconnects += 1
                    self._connected.set()
                return
            delay = min(delay * 2, BACKOFF_MAX)


def connect(name=None, hub=None, **options) -> Client:
    """A blocking client: arguments first, then the launcher's environment."""
    return Client(Options.from_env(name, hub, **options))
