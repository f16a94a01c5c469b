"""The machine's OPC UA address space, named after OPC 40501 (Machine Tools) where it fits, and its updates."""

from __future__ import annotations

from dataclasses import dataclass, field

from console.engine.api import Status

NAMESPACE_URI = "urn:mill-console:machine"
AXES = ("X", "Y", "Z")

# OPC 40501's MachineTool OperationMode values, from our task states
OPERATION_MODE = {"ESTOP": "MANUAL", "OFF": "MANUAL", "IDLE": "MANUAL", "HOMING": "SETUP", "JOG": "MANUAL",
                  "AUTO": "AUTOMATIC", "MDI": "MDA", "FAULT": "MANUAL"}


@dataclass
class MachineNodes:
    """Every variable the server updates, by a flat name; methods live in `control`."""
    variables: dict = field(default_factory=dict)
    control: object = None
    last: dict = field(default_factory=dict)


def status_values(st: Status, remote_armed: bool, last_fault: tuple[str, float], time_left_s: float = -1.0) -> dict:
    """The flat name -> value map the address space shows for one status snapshot."""
    values = {
        "Monitoring.MachineTool.EStop": st.state.value == "ESTOP",
        "Monitoring.MachineTool.MachineOn": bool(st.enabled),
        "Monitoring.MachineTool.OperationMode": OPERATION_MODE.get(st.state.value, "MANUAL"),
        "Monitoring.MachineTool.TaskState": st.state.value if st.engine_alive else "LOST",
        "Monitoring.MachineTool.AutoState": st.auto_state.value,
        "Monitoring.MachineTool.Fault": st.fault or "",
        "Monitoring.MachineTool.EngineAlive": bool(st.engine_alive),
        "Monitoring.MachineTool.RemoteArmed": bool(remote_armed),
        "Monitoring.Channel.FeedOverride": float(st.feed_override) * 100.0,
        "Monitoring.Channel.RapidOverride": float(st.rapid_override) * 100.0,
        "Monitoring.Channel.FeedCommanded": float(st.feed_cmd),
        "Monitoring.Channel.FeedActual": float(st.feed_actual),
        "Monitoring.Spindle.Rpm": float(st.spindle_rpm),
        "Monitoring.Spindle.Direction": int(st.spindle_dir),
        "Production.ActiveProgram.Name": st.program_name or "",
        "Production.ActiveProgram.Line": int(st.line),
        "Production.ActiveProgram.Block": int(st.block_index),
        "Production.ActiveProgram.BlocksTotal": int(st.blocks_total),
        "Production.ActiveProgram.Progress": (100.0 * st.block_index / st.blocks_total) if st.blocks_total else 0.0,
        "Production.ActiveProgram.DistanceToGo": float(st.distance_to_go),
        "Production.ActiveProgram.EstimatedTimeLeftS": float(time_left_s),     # -1: no estimate
        "Notification.LastFault.Text": last_fault[0],
        "Notification.LastFault.TimeS": float(last_fault[1]),
    }
    for i, a in enumerate(AXES):
        base = f"Monitoring.Axes.{a}"
        values[f"{base}.MachinePosition"] = float(st.machine_pos[i])
        values[f"{base}.WorkPosition"] = float(st.machine_pos[i] - st.work_offset[i])
        values[f"{base}.FollowingError"] = float(st.ferror[i])
        values[f"{base}.Homed"] = bool(st.homed[i])
    return values


async def build(server, idx: int, profile) -> MachineNodes:
    """Objects/Machines/<name>/{Identification, Monitoring, Production, Notification, Control}."""
    from asyncua import ua

    machines = await server.nodes.objects.add_folder(idx, "Machines")
    machine = await machines.add_object(idx, profile.name)
    ident = await machine.add_object(idx, "Identification")
    for name, value in (("ProfileName", profile.name), ("Model", profile.description), ("Units", profile.units),
                        ("SampleRateHz", float(profile.sample_hz))):
        await ident.add_variable(idx, name, value)
    nodes = MachineNodes()
    folders: dict[str, object] = {}
    for dotted, value in _initial_values().items():
        *path, leaf = dotted.split(".")
        parent = machine
        for depth in range(len(path)):
            key = ".".join(path[:depth + 1])
            if key not in folders:
                folders[key] = await parent.add_object(idx, path[depth])
            parent = folders[key]
        variant = ua.Variant(value, _variant_type(value))
        nodes.variables[dotted] = await parent.add_variable(idx, leaf, variant)
    nodes.control = await machine.add_object(idx, "Control")
    return nodes


def _variant_type(value):
    from asyncua import ua
    if isinstance(value, bool):
        return ua.VariantType.Boolean
    if isinstance(value, int):
        return ua.VariantType.Int64
    if isinstance(value, float):
        return ua.VariantType.Double
    return ua.VariantType.String


def _initial_values() -> dict:
    return status_values(Status(engine_alive=False), False, ("", 0.0))


async def update(nodes: MachineNodes, values: dict) -> int:
    """Write only what changed (each write is a data change a subscriber sees); returns how many."""
    from asyncua import ua
    changed = 0
    for name, value in values.items():
        if nodes.last.get(name) == value:
            continue
        nodes.last[name] = value
        await nodes.variables[name].write_value(ua.Variant(value, _variant_type(value)))
        changed += 1
    return changed
