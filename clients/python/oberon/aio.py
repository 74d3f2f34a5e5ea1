"""The asyncio client: the same protocol (Session) on asyncio streams. A
reader task answers pings, queues what arrives and reconnects after the
hub goes away. `async with await oberon.aio.connect("name") as bus:`."""

import asyncio
import itertools
import typing

from . import messages as m
from .errors import NotConnected, OberonError, ProtocolError, Refused
from .inbox import Inbox
from .options import Options
from .session import Session
from .wire import FrameReader

BACKOFF_START, BACKOFF_MAX = 0.05, 2.0


async def _open_link(options: Options, session: Session):
    host, port = options.address()
    context = options.ssl_context()
    sock = options.socket()
    sock.setblocking(False)
    try:
        await asyncio.wait_for(asyncio.get_running_loop().sock_connect(sock, (host, port)), options.timeout)
        reader_stream, writer = await asyncio.wait_for(
            asyncio.open_connection(sock=sock, ssl=context, server_hostname=host if context else None),
            options.timeout,
        )
    except (OSError, asyncio.TimeoutError) as e:
        sock.close()
        raise NotConnected(f"cannot connect to the hub at {options.hub}: {e}") from None
    try:
        writer.write(session.hello())
        frames = FrameReader(session.peer)
        while (frame := frames.next()) is None:
            data = await asyncio.wait_for(reader_stream.read(65536), options.timeout)
            if not data:
                raise NotConnected(f"the hub at {options.hub} closed the connection during the handshake")
            frames.feed(data)
        welcome = session.on_reply(*frame)
        frames.max_frame = int(welcome.max_frame) or frames.max_frame
        return reader_stream, writer, frames
    except (OSError, asyncio.TimeoutError) as e:
        writer.close()
        raise NotConnected(f"handshake with the hub at {options.hub}: {e}") from None
    except OberonError:
        writer.close()
        raise


class AsyncClient:
    def __init__(self, options: Options):
        self.options = options
        self.session = Session(options)
        self.reconnects = 0
        self.inbox = Inbox(options.queue_frames)
        self._wake = asyncio.Event()
        self._connected = asyncio.Event()
        self._closed = False
        self._pongs: typing.Dict[int, asyncio.Future] = {}
        self._nonces = itertools.count(1)
        self._task = None

    async def _start(self) -> "AsyncClient":
        self._stream, self._writer, self._frames = await _open_link(self.options, self.session)
        self._connected.set()
        self._task = asyncio.get_running_loop().create_task(self._run())
        return self

    async def __aenter__(self):
        return self

    async def __aexit__(self, *exc):
        await self.close()

    async def _write(self, data: bytes) -> None:
        try:
            await asyncio.wait_for(self._connected.wait(), self.options.timeout)
        except asyncio.TimeoutError:
            raise NotConnected(f"the hub at {self.options.hub} is not reachable") from None
        if self._closed:
            raise NotConnected(f"{self.options.name}: the client is closed")
        self._writer.write(data)
        try:
            await self._writer.drain()
        except OSError:
            self._connected.clear()
            raise NotConnected(f"the link to the hub at {self.options.hub} broke while sending") from None

    async def subscribe(self, name: str = "*", source: str = "*") -> int:
        sub_id, frame = self.session.subscribe(name, source)
        await self._write(frame)
        return sub_id

    async def unsubscribe(self, sub_id: int) -> None:
        await self._write(self.session.unsubscribe(sub_id))

    async def publish(self, name: str, value, source: typing.Optional[str] = None) -> int:
        seq = self.session.seq
        await self._write(self.session.message(name, value, source=source))
        return seq

    async def send(self, dest: str, name: str, value) -> int:
        seq = self.session.seq
        await self._write(self.session.message(name, value, dest=dest))
        return seq

    async def barrier(self) -> None:
        nonce = next(self._nonces)
        done = self._pongs[nonce] = asyncio.get_running_loop().create_future()
        try:
            await self._write(self.session.ping(nonce))
            await asyncio.wait_for(done, self.options.timeout)
        except asyncio.TimeoutError:
            raise NotConnected(f"the hub at {self.options.hub} did not answer a ping") from None
        finally:
            self._pongs.pop(nonce, None)

    async def recv(self, timeout: typing.Optional[float] = None):
        """The next Message, Dropped or DeliveryError; None after `timeout`."""
        loop = asyncio.get_running_loop()
        deadline = None if timeout is None else loop.time() + timeout
        while True:
            event = self.inbox.take()
            if event is not None:
                return event
            if self._closed:
                raise NotConnected(f"{self.options.name}: the client is closed")
            self._wake.clear()
            left = None if deadline is None else deadline - loop.time()
            if left is not None and left <= 0:
                return None
            try:
                await asyncio.wait_for(self._wake.wait(), left)
            except asyncio.TimeoutError:
                return None

    def __aiter__(self):
        return self

    async def __anext__(self):
        while True:
            event = await self.recv()
            if event is not None:
                return event

    async def close(self) -> None:
        self._closed = True
        self._wake.set()
        if self._task:
            self._task.cancel()
            try:
                await self._task
            except (asyncio.CancelledError, Exception):
                pass
        self._writer.close()

    def _push(self, event) -> None:
        self.inbox.push(event)
        self._wake.set()

    async def _run(self) -> None:
        while not self._closed:
            try:
                await self._read_until_gone()
            except ProtocolError as e:
                self.inbox.error = e
                self._wake.set()
            except (OSError, OberonError, asyncio.TimeoutError):
                pass
            self._connected.clear()
            self._writer.close()
            if self._closed or not self.options.reconnect:
                self._closed = True
                self._wake.set()
                return
            await self._reconnect()

    async def _read_until_gone(self) -> None:
        frames = self._frames
        while True:
            while (frame := frames.next()) is not None:
                event, answer = self.session.on_frame(*frame)
                if answer is not None:
                    self._writer.write(answer)
                if isinstance(event, m.Control__Pong):
                    waiter = self._pongs.get(int(event.nonce))
                    if waiter and not waiter.done():
                        waiter.set_result(None)
                elif event is not None:
                    self._push(event)
            data = await asyncio.wait_for(self._stream.read(262144), self.options.timeout)
            if not data:
                if frames.pending():
                    raise ProtocolError(f"{self.session.peer}: the connection ended inside a frame")
                return
            frames.feed(data)

    async def _reconnect(self) -> None:
        delay = BACKOFF_START
        while not self._closed:
            await asyncio.sleep(delay)
            try:
                stream, writer, frames = await _open_link(self.options, self.session)
            except Refused as e:
                self.inbox.error = e
                self._wake.set()
            except OberonError:
                pass
            else:
                for frame in self.session.resubscribe():
                    writer.write(frame)
                self._stream, self._writer, self._frames = stream, writer, frames
                self.reconnects += 1
                self._connected.set()
                return
            delay = min(delay * 2, BACKOFF_MAX)


async def connect(name=None, hub=None, **options) -> AsyncClient:
    """An asyncio client: arguments first, then the launcher's environment."""
    return await AsyncClient(Options.from_env(name, hub, **options))._start()
