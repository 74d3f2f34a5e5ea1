"""What a client has received and not yet handed out, shared by the
blocking and the asyncio client (each adds its own way to wait): bounded
in messages, with notices (Dropped, DeliveryError) never dropped, and an
error to raise once."""

import collections
import typing

from .events import Dropped, Message


class Inbox:
    def __init__(self, limit: int):
        self.limit = limit
        self.events = collections.deque()
        self.local_drops = 0
        self.error: typing.Optional[Exception] = None

    def __len__(self) -> int:
        return len(self.events)

    def push(self, event) -> None:
        if len(self.events) >= self.limit:
            self._evict()
        self.events.append(event)

    def _evict(self) -> None:
        """The oldest message goes; notices stay."""
        for i, event in enumerate(self.events):
            if isinstance(event, Message):
                del self.events[i]
                self.local_drops += 1
                return

    def take(self):
        """The next event, or None when there is none; raises a pending error once."""
        if self.local_drops:
            count, self.local_drops = self.local_drops, 0
            return Dropped(count, local=True)
        if self.events:
            return self.events.popleft()
        if self.error is not None:
            error, self.error = self.error, None
            raise error
        return None
