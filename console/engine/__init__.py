"""The engine: the real-time DPU/CLU cycle, its task states, and the two clients that reach it."""

from __future__ import annotations

from console.engine.api import Ack, AutoState, EngineClient, Event, LoopStats, Status, TaskState, TRACE_DTYPE


def connect(profile, card_spec: str = "sim", *, virtual: bool = True, card=None, clu=None, **options):
    """A started client: VirtualClient (in-process, virtual clock) or ProcessClient (spawned, real clock).

    card: a Card object to use instead of opening card_spec (virtual only; tests pass a SimCard).
    """
    if virtual:
        from console.cards.factory import open_card
        from console.engine.virtual_client import VirtualClient
        client = VirtualClient(profile, card if card is not None else open_card(card_spec, profile), clu)
    else:
        if card is not None or clu is not None:
            raise ValueError("the process client opens its card in the engine process: pass card_spec")
        from console.engine.process_client import ProcessClient
        client = ProcessClient(profile, card_spec, **options)
    client.start()
    return client


__all__ = ["Ack", "AutoState", "EngineClient", "Event", "LoopStats", "Status", "TaskState", "TRACE_DTYPE",
           "connect"]
