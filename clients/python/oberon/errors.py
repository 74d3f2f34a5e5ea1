"""The errors the package raises; each message names the peer or file and what was wrong."""


class OberonError(Exception):
    """Base of every error of this package."""


class ProtocolError(OberonError):
    """The peer broke the wire protocol (docs/wire-protocol.md): the connection is closed."""


class Refused(OberonError):
    """The hub refused the Hello: `reason` is the RefuseReason's name, `message` the hub's text."""

    def __init__(self, hub, reason, message):
        super().__init__(f"the hub at {hub} refused the connection: {reason}: {message}")
        self.reason = reason
        self.message = message


class NotConnected(OberonError):
    """The link is down (the hub is gone) and did not come back in time."""


class UnknownMessage(OberonError, KeyError):
    """A message name the catalogue does not know."""

    def __str__(self):
        return self.args[0]


class DecodeError(OberonError, ValueError):
    """A payload or record that does not decode as its schema says."""


class LogError(OberonError):
    """A log file that cannot be read."""
