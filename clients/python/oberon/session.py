"""One client's protocol state, without I/O: the Hello and its answer,
subscriptions (sent again after a reconnect), outgoing headers with their
sequence numbers, and what each incoming frame means."""

import time
import typing

from . import catalogue, wire
from . import messages as m
from .errors import ProtocolError, Refused
from .events import DeliveryError, Dropped, Message, decode_message
from .options import Options


class Session:
    def __init__(self, options: Options):
        self.options = options
        self.peer = f"hub {options.hub}"
        self.seq = 0
        self.filters: typing.Dict[int, typing.Tuple[str, str]] = {}
        self._next_id = 1
        self.welcome: typing.Optional[m.HelloReply__Welcome] = None

    def hello(self) -> bytes:
        o = self.options
        overflow = m.Overflow__DropNewest() if o.drop_newest else m.Overflow__DropOldest()
        return wire.hello_frame(
            m.Hello(o.name, o.version, o.token, o.replay, o.queue_frames, o.queue_bytes, overflow)
        )

    def on_reply(self, header: bytes, payload: bytes) -> m.HelloReply__Welcome:
        reply = wire.decode_hello_reply(self.peer, header, payload)
        if isinstance(reply, m.HelloReply__Refused):
            raise Refused(self.options.hub, wire.refuse_reason(reply.reason), reply.message)
        self.welcome = reply
        return reply

    @property
    def replay_granted(self) -> typing.Optional[bool]:
        """Whether the hub granted replay, when its Welcome says (protocol 2's
        Welcome has no such field yet: None, and a refused frame comes back
        as a DeliveryError)."""
        return getattr(self.welcome, "replay", None) if self.options.replay else False

    def subscribe(self, name: str, source: str) -> typing.Tuple[int, bytes]:
        sub_id = self._next_id
        self._next_id += 1
        self.filters[sub_id] = (name, source)
        return sub_id, wire.control_frame(m.Control__Subscribe(sub_id, name, source))

    def unsubscribe(self, sub_id: int) -> bytes:
        self.filters.pop(sub_id, None)
        return wire.control_frame(m.Control__Unsubscribe(sub_id))

    def resubscribe(self) -> typing.List[bytes]:
        return [wire.control_frame(m.Control__Subscribe(i, n, s)) for i, (n, s) in self.filters.items()]

    def ping(self, nonce: int) -> bytes:
        return wire.control_frame(m.Control__Ping(nonce))

    def message(self, name: str, value, dest=None, source=None, stamp=None) -> bytes:
        """A message frame for `value`: the catalogue's type for a catalogue
        name, else by the value's class (float, str, bytes, KeyValues...)."""
        t = catalogue.payload_type_for(name, value)
        payload = t.encode(value)
        header = m.Header(
            name,
            source or self.options.name,
            dest,
            self.seq,
            time.time_ns() if stamp is None else stamp,
            t.schema,
        )
        self.seq += 1
        return wire.message_frame(header, payload)

    def on_frame(self, header: bytes, payload: bytes):
        """(event for the receiver or None, frame to send back or None)."""
        if header:
            return decode_message(wire.decode_header(self.peer, header), payload), None
        control = wire.decode_control(self.peer, payload)
        if isinstance(control, m.Control__Ping):
            return None, wire.control_frame(m.Control__Pong(control.nonce))
        if isinstance(control, m.Control__Pong):
            return control, None
        if isinstance(control, m.Control__Dropped):
            return Dropped(int(control.count)), None
        if isinstance(control, m.Control__DeliveryError):
            return DeliveryError(int(control.seq), control.dest, control.reason), None
        raise ProtocolError(f"{self.peer}: sent a {type(control).__name__.split('__')[-1]}, which only clients send")
