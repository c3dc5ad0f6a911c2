# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""What the page may say to the server, checked before anything reaches LAMMPS.

Messages are JSON objects with a "cmd".  check() returns the message in the form the worker
takes, or raises Rejected with a sentence for the user.
"""

import math
import re

from .. import presets
from .scenes import PARAMETERS, SCENES
from .worker import COLOURS

MAX_MESSAGE_BYTES = 4096
MAX_STEPS = 100000
MAX_RECORD_FRAMES = 600


class Rejected(ValueError):
    pass


def number(value, name):
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise Rejected(f"{name} must be a number, got {str(value)[:40]!r}")
    try:
        value = float(value)
    except OverflowError:        # an integer of hundreds of digits
        raise Rejected(f"{name} must be a finite number, got an integer of "
                       f"{len(str(value))} digits") from None
    if not math.isfinite(value):
        raise Rejected(f"{name} must be finite, got {value!r}")
    return value


def text(value, what):
    """A string field, or Rejected (a list or an object cannot name anything)."""
    if not isinstance(value, str):
        raise Rejected(f"{what} must be a string, got {type(value).__name__}")
    return value


def check(message):
    """A validated command dict, or Rejected."""
    if not isinstance(message, dict):
        raise Rejected("a message must be a JSON object")
    cmd = message.get("cmd")
    if not isinstance(cmd, str):
        raise Rejected(f"unknown command {str(cmd)[:40] if cmd is not None else None!r}")
    if cmd == "scene":
        name = text(message.get("name"), "the scene name")
        if name not in SCENES:
            raise Rejected(f"unknown scene {name!r}; the scenes are {', '.join(SCENES)}")
        return {"cmd": "scene", "name": name}
    if cmd == "set":
        name = text(message.get("name"), "the parameter name")
        if name not in PARAMETERS:
            raise Rejected(f"unknown parameter {name!r}; the parameters are "
                           f"{', '.join(PARAMETERS)}")
        value = number(message.get("value"), name)
        low, high = PARAMETERS[name]
        if not low <= value <= high:
            raise Rejected(f"{name} = {value:g} is out of range [{low:g}, {high:g}]")
        return {"cmd": "set", "name": name, "value": value}
    if cmd == "preset":
        name = text(message.get("name"), "the preset name")
        if name not in presets.NAMES:
            raise Rejected(f"unknown preset {name!r}; the presets are {', '.join(presets.NAMES)}")
        law = presets.load(name)
        return {"cmd": "preset", "name": name, "params": {key: law[key] for key in presets.LAW}}
    if cmd in ("pause",):
        value = message.get("value")
        if not isinstance(value, bool):
            raise Rejected("pause takes true or false")
        return {"cmd": "pause", "value": value}
    if cmd == "step":
        steps = message.get("steps", 10)
        if isinstance(steps, bool) or not isinstance(steps, int) or not 1 <= steps <= MAX_STEPS:
            raise Rejected(f"step takes a whole number of steps from 1 to {MAX_STEPS}")
        return {"cmd": "step", "steps": steps}
    if cmd == "colour":
        value = message.get("value")
        if not isinstance(value, str) or value not in COLOURS:
            raise Rejected(f"colour by one of {', '.join(COLOURS)}, not {value!r}")
        return {"cmd": "colour", "value": value}
    if cmd in ("reset", "safe_dt"):
        return {"cmd": cmd}
    if cmd == "record":
        frames = message.get("frames", 100)
        if isinstance(frames, bool) or not isinstance(frames, int) or \
                not 1 <= frames <= MAX_RECORD_FRAMES:
            raise Rejected(f"record takes 1 to {MAX_RECORD_FRAMES} frames")
        name = message.get("folder", "recording")
        if not isinstance(name, str) or not re.fullmatch(r"[A-Za-z0-9_-]{1,40}", name):
            raise Rejected("a recording folder name is 1-40 letters, digits, - or _")
        return {"cmd": "record", "frames": frames, "folder": name}
    if cmd == "report":
        fps = number(message.get("fps"), "fps")
        return {"cmd": "report", "fps": max(0.0, min(fps, 1000.0))}
    raise Rejected(f"unknown command {cmd!r}")


class RateLimit:
    """At most `rate` messages per second on average, in bursts of up to `burst`."""

    def __init__(self, rate=40.0, burst=80, clock=None):
        import time
        self.rate, self.burst = rate, burst
        self.clock = clock or time.monotonic
        self.tokens, self.last = float(burst), self.clock()
        self.told = False    # the client was told it is over the rate (once per burst)

    def available(self):
        now = self.clock()
        self.tokens = min(self.burst, self.tokens + (now - self.last) * self.rate)
        self.last = now
        return self.tokens

    def allow(self):
        if self.available() >= 1.0:
            self.tokens -= 1.0
            return True
        return False


class SharedBudget:
    """What all pages together may have accepted: `rate` per second in bursts of `burst`,
    shared fairly.  The second half of the pool is kept for the pages that have taken less than
    an equal share this second, so one page that takes all it can leaves the others theirs
    (a page reconnecting to start each time with a fresh burst of its own limit included)."""

    def __init__(self, rate=120.0, burst=240, clock=None):
        import time
        self.pool = RateLimit(rate, burst, clock)
        self.clock = clock or time.monotonic
        self.window, self.taken = self.clock(), {}

    def allow(self, who, pages):
        now = self.clock()
        if now - self.window >= 1.0:
            self.window, self.taken = now, {}
        share = self.pool.rate / max(1, pages)
        if self.taken.get(who, 0) >= share and self.pool.available() < 0.5 * self.pool.burst:
            return False
        if not self.pool.allow():
            return False
        self.taken[who] = self.taken.get(who, 0) + 1
        return True


class ClientFrameScanner:
    """Follows the frame boundaries of a client's websocket byte stream and says whether every
    frame is masked, as RFC 6455 (section 5.1) requires of a client.  A browser always masks;
    an unmasked frame comes from a hand-made client, and the server must close the connection.
    aiohttp 3.8 accepts such frames and offers no setting to refuse them, so the stream is read
    here before aiohttp parses it."""

    def __init__(self):
        self._header = bytearray()
        self._payload_left = 0

    def feed(self, data):
        """False as soon as a frame header without the mask bit has arrived."""
        at = 0
        while at < len(data):
            if self._payload_left:
                step = min(self._payload_left, len(data) - at)
                self._payload_left -= step
                at += step
                continue
            self._header.append(data[at])
            at += 1
            if len(self._header) < 2:
                continue
            if not self._header[1] & 0x80:
                return False
            length_flag = self._header[1] & 0x7F
            extended = {126: 2, 127: 8}.get(length_flag, 0)
            if len(self._header) < 2 + extended + 4:      # + the 4-byte masking key
                continue
            self._payload_left = (int.from_bytes(self._header[2:2 + extended], "big")
                                  if extended else length_flag)
            self._header.clear()
        return True
