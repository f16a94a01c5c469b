"""The status line shows the engine's largest frame gap beside the loop figures (issue 20)."""

from __future__ import annotations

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
