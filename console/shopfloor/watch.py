"""A read-only OPC UA client: subscribe to every variable of the machine and report the changes."""

from __future__ import annotations

import asyncio

from console.shopfloor.address_space import NAMESPACE_URI


async def machine_variables(client) -> dict:
    """{dotted browse path: node} under Objects/Machines, found by browsing (no fixed node ids)."""
    idx = await client.get_namespace_index(NAMESPACE_URI)
    machines = await client.nodes.objects.get_child([f"{idx}:Machines"])
    found, stack = {}, [(machines, "")]
    while stack:
        node, prefix = stack.pop()
        for child in await node.get_children():
            name = (await child.read_browse_name()).Name
            path = f"{prefix}.{name}" if prefix else name
            cls = (await child.read_node_class()).name
            if cls == "Variable":
                found[path] = child
            elif cls == "Object":
                stack.append((child, path))
    return found


async def watch(url: str, seconds: float, on_change=None, interval_ms: int = 50) -> int:
    """Subscribe for `seconds`; on_change(path, value) for each data change; returns how many there were."""
    from asyncua import Client
    count = [0]

    async with Client(url) as client:
        variables = await machine_variables(client)
        names = {node.nodeid: path for path, node in variables.items()}

        class Handler:
            def datachange_notification(self, node, value, data):
                count[0] += 1
                if on_change is not None:
                    on_change(names.get(node.nodeid, str(node)), value)

        sub = await client.create_subscription(interval_ms, Handler())
        await sub.subscribe_data_change(list(variables.values()))
        await asyncio.sleep(seconds)
    return count[0]


def watch_process_main(url: str, seconds: float, out) -> None:
    """multiprocessing target: put ("notifications", n) on `out` when done."""
    import logging
    logging.getLogger("asyncua").setLevel(logging.ERROR)
    out.put(("notifications", asyncio.run(watch(url, seconds))))
