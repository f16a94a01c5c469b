"""The status line shows the engine's largest frame gap beside the loop figures (issue 20)."""

from __future__ import annotations

from dataclasses import replace

from ui_fakes import FakeEngineClient
from ui_helpers import advance, make_app, widget_text

from console.engine import connect


async def test_the_largest_frame_gap_is_on_the_status_line(lc30a):
    client = FakeEngineClient(lc30a)
    client.frame_gap_ms = 6.7                       # one period at 150 Hz: a frame every sample
    app = make_app(client, lc30a)
    async with app.run_test(size=(80, 24)) as pilot:
        await advance(pilot, app, client)
        text = widget_text(app, "#status")
        assert "gap 6.7ms" in text, text
        assert "card fake" in text                      # still fits at 80 columns
        client.frame_gap_ms = 41.3                      # six periods without a frame
        await advance(pilot, app, client, 0.01)
        line = app.main.query_one("#status").render()
        gap = next(span for span in line.spans if "gap" in line.plain[span.start:span.end])
        assert "gap 41.3ms" in line.plain[gap.start:gap.end] and "yellow" in str(gap.style)


async def test_the_real_engines_figure_reaches_the_screen(lc30a):
    client = connect(lc30a, "sim", virtual=True)
    app = make_app(client, lc30a)
    try:
        async with app.run_test(size=(160, 48)) as pilot:
            await advance(pilot, app, client, 0.5)
            status = client.status()
            assert status.max_frame_gap_ms > 0
            assert f"gap {status.max_frame_gap_ms:.1f}ms" in widget_text(app, "#status")
    finally:
        client.close()


async def test_a_long_program_name_gives_way_to_the_card_at_80_columns(lc30a):
    client = FakeEngineClient(lc30a)
    client.frame_gap_ms = 12.5
    app = make_app(client, lc30a)
    async with app.run_test(size=(80, 24)) as pilot:
        await advance(pilot, app, client)
        widget = app.main.query_one("#status")
        old = client.status()
        status = replace(old, line=1234, block_index=567, blocks_total=25652, loop=replace(old.loop, overruns=226))
        widget.show(status, ("fusion360_mpcnc_adaptive_roughing_long_name.ngc", True))
        second = widget.render().plain.split("\n")[1]
        assert len(second) <= 80, second
        assert second.endswith("card fake"), second
        assert "line 1234 blk 567/25652 f…" in second, second     # the name gave way, marked
