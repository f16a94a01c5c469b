"""The status snapshot as a flat float64 vector plus rarely-changing texts, and back to api.Status."""

from __future__ import annotations

import math
import struct

import numpy as np

from console.engine.api import AutoState, LoopStats, Status, TaskState
from console.engine.frame_gap import GAP_LABELS, gaps_by_label

STATES = list(TaskState)
AUTO_STATES = list(AutoState)
STATE_INDEX = {s: i for i, s in enumerate(STATES)}
AUTO_INDEX = {s: i for i, s in enumerate(AUTO_STATES)}

# name -> (first index, length) in the status vector
FIELDS = {}
_n = 0
for _name, _len in (("heartbeat", 1), ("time_s", 1), ("state", 1), ("auto_state", 1), ("enabled", 1),
                    ("homed", 3), ("machine_pos", 3), ("commanded_pos", 3), ("work_offset", 3),
                    ("ferror", 3), ("dac", 3), ("table_pos", 3), ("feed_override", 1),
                    ("rapid_override", 1), ("single_block", 1), ("line", 1), ("block_index", 1),
                    ("blocks_total", 1), ("feed_cmd", 1), ("feed_actual", 1), ("distance_to_go", 1),
                    ("spindle_rpm", 1), ("spindle_dir", 1), ("text_gen", 1), ("estop_input", 1),
                    ("rate_hz", 1), ("frame_gap_ms", 1), ("frame_gap_run_ms", 1),
                    ("frame_gaps_ms", len(GAP_LABELS))):
    FIELDS[_name] = (_n, _len)
    _n += _len
VECTOR_LEN = _n
IDX = {k: v[0] for k, v in FIELDS.items()}
LINE = IDX["line"]
GAPS_FIRST = IDX["frame_gap_ms"]          # the frame gaps' figures run from here to the end of the vector
assert GAPS_FIRST + 2 + len(GAP_LABELS) == VECTOR_LEN


NAN = math.nan


def values(eng) -> tuple:
    """The engine's numbers in FIELDS order (VECTOR_LEN of them), from plain floats."""
    return (*head_values(eng), *eng.frame_gaps.status_ms())


def head_values(eng) -> tuple:
    """values() up to the frame gaps (the vector from GAPS_FIRST on: a tuple rebuilt only when one changes).

    One tuple display, the 3-vectors spliced in whole (one list extend each, cheaper than three
    subscripts): the status publish builds it every sample.
    """
    line, block, total, feed_cmd, to_go = eng.program_numbers()
    # DRO: actual motor position less the pitch trim and the backlash correction the planner is adding
    trim, act, ref, path = eng.pitch.trim, eng.actual, eng.ref, eng.path_ref
    t0, t1, t2 = eng.table_pos
    return (eng.sample, eng.time_s, STATE_INDEX[eng.state], AUTO_INDEX[eng.auto_state], eng.enabled,
            *eng.homed,
            act[0] - (ref[0] - path[0]) - trim[0], act[1] - (ref[1] - path[1]) - trim[1],
            act[2] - (ref[2] - path[2]) - trim[2],
            *path, *eng.work_offset, *eng.ferr, *eng.dac,
            NAN if t0 is None else t0, NAN if t1 is None else t1, NAN if t2 is None else t2,
            eng.feed_override, eng.rapid_override, eng.single_block, line, block, total, feed_cmd,
            eng.feed_actual, to_go, eng.spindle_rpm, eng.spindle_dir, eng.text_gen, eng.estop_input,
            1.0 / eng.period_s)


def pack(eng, vec: np.ndarray) -> None:
    """Write the engine's numbers into vec (preallocated, VECTOR_LEN float64), in FIELDS order."""
    vec[:] = values(eng)


class StatusPacker:
    """values() straight into a float64 buffer (shared memory): struct.pack_into, a memcpy's cost.

    The frame gaps' figures (the vector's tail) are packed only when FrameGaps.status_ms() hands out
    another tuple (it rebuilds it when a figure changes; the same tuple is the same numbers). Whoever
    else writes the vector into the same buffer calls forget(), so the next pack writes them again.
    """

    def __init__(self):
        # native order and size: the same bytes as "=" on this layout (all float64), packed by memcpy per item
        self._pack_head = struct.Struct(f"@{GAPS_FIRST}d").pack_into
        self._pack_gaps = struct.Struct(f"@{VECTOR_LEN - GAPS_FIRST}d").pack_into
        self._gaps = None                 # the status_ms() tuple packed last

    def forget(self) -> None:
        self._gaps = None

    def pack_into(self, eng, buf, offset: int) -> tuple:
        """Returns the head values it packed (the caller may want one: the trace's line)."""
        v = head_values(eng)
        self._pack_head(buf, offset, *v)
        gaps = eng.frame_gaps.status_ms()
        if gaps is not self._gaps:
            self._pack_gaps(buf, offset + 8 * GAPS_FIRST, *gaps)
            self._gaps = gaps
        return v


def texts(eng) -> dict:
    """The string fields (they change rarely; text_gen tells when)."""
    src = eng.source
    homing = src if src is not None and src.name == "homing" else None
    return {
        "fault": eng.fault,
        "homing_axis": "xyz"[homing.axis] if homing is not None and homing.axis >= 0 else "",
        "homing_phase": homing.phase if homing is not None else "",
        "motion": src.name if src is not None else "",
        "program_name": eng.program.name if eng.program is not None else "",
        "limits": list(eng.limits_active),
        "card": getattr(eng.card, "name", ""),
        "policy": eng.policy,
    }


def _xyz(vec, name, cast=float):
    k = IDX[name]
    return tuple(cast(v) for v in vec[k:k + 3])


def unpack(vec: np.ndarray, txt: dict, seq: int = 0, loop: LoopStats | None = None,
           alive: bool = True, lost_reason: str = "") -> Status:
    i = IDX
    table = tuple(None if math.isnan(v) else float(v) for v in vec[i["table_pos"]:i["table_pos"] + 3])
    return Status(
        seq=seq, heartbeat=int(vec[i["heartbeat"]]), time_s=float(vec[i["time_s"]]),
        state=STATES[int(vec[i["state"]])], auto_state=AUTO_STATES[int(vec[i["auto_state"]])],
        enabled=bool(vec[i["enabled"]]) and alive, homed=_xyz(vec, "homed", bool),
        machine_pos=_xyz(vec, "machine_pos"), commanded_pos=_xyz(vec, "commanded_pos"),
        work_offset=_xyz(vec, "work_offset"), ferror=_xyz(vec, "ferror"), dac=_xyz(vec, "dac", int),
        table_pos=table, feed_override=float(vec[i["feed_override"]]),
        rapid_override=float(vec[i["rapid_override"]]), single_block=bool(vec[i["single_block"]]),
        line=int(vec[i["line"]]), block_index=int(vec[i["block_index"]]),
        blocks_total=int(vec[i["blocks_total"]]), feed_cmd=float(vec[i["feed_cmd"]]),
        feed_actual=float(vec[i["feed_actual"]]), distance_to_go=float(vec[i["distance_to_go"]]),
        spindle_rpm=float(vec[i["spindle_rpm"]]), spindle_dir=int(vec[i["spindle_dir"]]),
        fault=txt.get("fault", "") if alive else lost_reason,
        homing_axis=txt.get("homing_axis", ""), homing_phase=txt.get("homing_phase", ""),
        loop=loop or LoopStats(rate_hz=float(vec[i["rate_hz"]]), policy=txt.get("policy", "")),
        card=txt.get("card", ""), engine_alive=alive, motion=txt.get("motion", ""),
        program_name=txt.get("program_name", ""), estop_input=bool(vec[i["estop_input"]]),
        limits=tuple(txt.get("limits", ())),
        max_frame_gap_ms=float(vec[i["frame_gap_ms"]]), run_frame_gap_ms=float(vec[i["frame_gap_run_ms"]]),
        frame_gaps_ms=tuple(gaps_by_label(vec[i["frame_gaps_ms"]:i["frame_gaps_ms"] + len(GAP_LABELS)]).items()),
    )
