"""What both engine clients share: named command methods, program chunking and checks, the client watchdog."""

from __future__ import annotations

import math

import numpy as np

from console.engine.api import Ack, Event
from console.gcode.canon import BLOCK_DTYPE, MOTION_KINDS

CHUNK_BLOCKS = 256          # blocks per load_program chunk (~26 kB: one command per sample at most)
CLIENT_TIMEOUT_S = 1.0      # the engine stops motion when the client's heartbeat is older than this (0.5 s tripped on a loaded 2-core box)


class HeartbeatWatch:
    """Says when a counter that should keep changing has stopped for longer than timeout_s."""

    def __init__(self, timeout_s: float, now_s: float = 0.0):
        self.timeout_s = timeout_s
        self.last_value = None
        self.last_change_s = now_s

    def see(self, value, now_s: float) -> bool:
        """Feed the counter's present value; returns True once it has been still for too long."""
        if value != self.last_value:
            self.last_value = value
            self.last_change_s = now_s
            return False
        return now_s - self.last_change_s > self.timeout_s


def check_program(blocks: np.ndarray, profile) -> str:
    """A cheap client-side check before sending: dtype and end points inside the soft limits."""
    if blocks.dtype != BLOCK_DTYPE:
        return "blocks must be a BLOCK_DTYPE array"
    if len(blocks) == 0:
        return "program has no blocks"
    moves = blocks[np.isin(blocks["kind"], [int(k) for k in MOTION_KINDS])]
    for i, name in enumerate(("x", "y", "z")):
        ax = profile.axes[name]
        ends = moves["end"][:, i]
        if len(ends) and (ends.min() < ax.soft_min - 1e-9 or ends.max() > ax.soft_max + 1e-9):
            return f"program leaves the {name} soft limits {ax.soft_min:g}..{ax.soft_max:g}"
        if len(ends) and not np.all(np.isfinite(ends)):
            return "program has non-finite positions"
    return ""


def event_of(raw) -> Event:
    kind, t, text, data = raw
    return Event(kind, float(t), str(text), dict(data))


class ClientBase:
    """Named methods for every command of api.EngineClient; subclasses provide command()."""

    profile = None

    def command(self, name: str, /, **args) -> Ack:  # pragma: no cover - overridden
        raise NotImplementedError

    def _client_side(self, name: str, args: dict) -> Ack | None:
        """command("load_program", ...) and command("mdi", blocks=array) work as the methods do."""
        try:
            if name == "load_program":
                return self.load_program(**args)
            if name == "mdi" and not isinstance(args.get("blocks"), (bytes, bytearray)):
                return self.mdi(**args)
        except TypeError as exc:
            return Ack(0, False, f"bad arguments for {name}: {exc}")
        return None

    def estop(self): return self.command("estop")
    def estop_reset(self): return self.command("estop_reset")
    def machine_on(self): return self.command("machine_on")
    def machine_off(self): return self.command("machine_off")
    def reset(self): return self.command("reset")
    def home(self, axis=None): return self.command("home", axis=axis)
    def jog(self, axis, direction, rapid=False): return self.command("jog", axis=axis, direction=direction, rapid=rapid)
    def jog_increment(self, axis, step): return self.command("jog_increment", axis=axis, step=step)
    def jog_stop(self, axis=None): return self.command("jog_stop", axis=axis)
    def set_jog_feed(self, feed): return self.command("set_jog_feed", feed=feed)
    def run(self, from_line=0): return self.command("run", from_line=from_line)
    def step(self): return self.command("step")
    def hold(self): return self.command("hold")
    def resume(self): return self.command("resume")
    def abort(self): return self.command("abort")
    def set_feed_override(self, value): return self.command("set_feed_override", value=value)
    def set_rapid_override(self, value): return self.command("set_rapid_override", value=value)
    def set_single_block(self, on): return self.command("set_single_block", on=on)
    def touch_off(self, axis, value): return self.command("touch_off", axis=axis, value=value)
    def spindle(self, rpm, direction): return self.command("spindle", rpm=rpm, direction=direction)
    def open_loop(self, axis, dac_counts, duration_s):
        return self.command("open_loop", axis=axis, dac_counts=dac_counts, duration_s=duration_s)
    def set_axis(self, axis, **params): return self.command("set_axis", axis=axis, **params)
    def set_backlash_comp(self, enabled): return self.command("set_backlash_comp", enabled=enabled)

    def mdi(self, blocks) -> Ack:
        arr = np.asarray(blocks)
        if arr.dtype != BLOCK_DTYPE:
            return Ack(0, False, "blocks must be a BLOCK_DTYPE array")
        return self.command("mdi", blocks=arr.tobytes())

    def load_program(self, blocks, name: str = "program", tools: dict | None = None) -> Ack:
        """Checks the blocks, then sends them in chunks; the Ack is the last chunk's (or the refusal).

        tools: tool number -> tool table comment, carried by the M6 "tool_change" event.
        """
        arr = np.asarray(blocks)
        problem = check_program(arr, self.profile)
        if problem:
            return Ack(0, False, problem)
        ack = self.command("program_begin", program_name=name, total=len(arr), tools=dict(tools or {}))
        if not ack.ok:
            return ack
        for start in range(0, len(arr), CHUNK_BLOCKS):
            ack = self.command("program_chunk", data=arr[start:start + CHUNK_BLOCKS].tobytes())
            if not ack.ok:
                return ack
        return self.command("program_end")

    # helpers for tests and the CLI
    def wait_until(self, predicate, timeout_s: float, poll_s: float = 0.02) -> bool:
        """Let engine time pass until predicate(status) holds (False on timeout)."""
        steps = max(1, int(math.ceil(timeout_s / poll_s)))
        for _ in range(steps):
            if predicate(self.status()):
                return True
            self.sleep(poll_s)
        return predicate(self.status())
