"""Native OberonSuite logs (MCAP, docs/logging.md): every message typed,
with its log time and header, in file order (the logger's receive order,
as `oberon log cat`). The `mcap` package reads the container."""

import fnmatch
import json
import re
import typing

from . import wire
from .errors import LogError, OberonError
from .events import Message, decode_message


def _glob(pattern: typing.Optional[str]):
    if pattern is None:
        return None
    # The suite's globs: `*` any run, `?` one character, case-sensitive.
    return re.compile(fnmatch.translate(pattern))


def read(path, only: typing.Optional[str] = None, source: typing.Optional[str] = None) -> typing.Iterator[Message]:
    """`for msg in oberon.log.read("trial.mcap", only="HEADING")`: name and
    source globs; a frame of an unknown schema comes as a raw Message."""
    try:
        from mcap.reader import make_reader
    except ImportError as e:
        raise LogError(f"{path}: reading logs needs the mcap package (pip install mcap zstandard): {e}") from None
    names, sources = _glob(only), _glob(source)
    try:
        f = open(path, "rb")
    except OSError as e:
        raise LogError(f"cannot open log {path}: {e.strerror}") from None
    with f:
        reader = make_reader(f)
        try:
            _check_protocol(path, reader)
            for schema, channel, record in reader.iter_messages(log_time_order=False):
                if names and not names.fullmatch(channel.topic):
                    continue
                if sources and not sources.fullmatch(channel.metadata.get("source", "")):
                    continue
                yield _message(path, record)
        except OberonError:
            raise
        except Exception as e:  # the mcap package's own errors name no common base
            raise LogError(f"{path}: {type(e).__name__}: {e}") from None


def _check_protocol(path, reader) -> None:
    try:
        for meta in reader.iter_metadata():
            if meta.name == "oberon.log":
                protocol = int(meta.metadata.get("protocol", wire.VERSION))
                if protocol != wire.VERSION:
                    raise LogError(
                        f"{path}: recorded in protocol {protocol}; this package reads protocol {wire.VERSION} "
                        f"(the Rust tools read it: `oberon log export {path} --format jsonl`)"
                    )
                return
    except OberonError:
        raise
    except Exception:
        return  # no summary (a file cut short): take the frames as they are


def _message(path, record) -> Message:
    reader = wire.FrameReader(f"{path}: message at log time {record.log_time}")
    reader.feed(record.data)
    frame = reader.next()
    if frame is None or reader.pending():
        raise LogError(f"{path}: the message at log time {record.log_time} is not one whole frame ({len(record.data)} bytes)")
    header, payload = frame
    if not header:
        raise LogError(f"{path}: the message at log time {record.log_time} is a control frame")
    return decode_message(wire.decode_header(reader.peer, header), payload, log_time=record.log_time)


def metadata(path) -> typing.Dict[str, typing.Dict[str, str]]:
    """The log's metadata records (oberon.log, oberon.mission, oberon.log.end)."""
    from mcap.reader import make_reader

    with open(path, "rb") as f:
        return {m.name: dict(m.metadata) for m in make_reader(f).iter_metadata()}


def to_jsonl(msg: Message) -> str:
    """One line shaped as `oberon log export --format jsonl` writes it."""
    line = {"t": msg.log_time, "name": msg.name, "source": msg.source, "dest": msg.dest,
            "seq": msg.seq, "stamp": msg.stamp, "schema": msg.schema, "payload": msg.plain()}
    if msg.raw:
        line["payload_hex"] = msg.payload.hex()
    return json.dumps(line)
