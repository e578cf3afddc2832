"""The progress bar of a long rendering: on a terminal after about a second, silent otherwise."""

from __future__ import annotations

import io

from rich.console import Console

from fprimepy.sim.progress import RenderProgress


def test_not_on_a_terminal_nothing_is_shown() -> None:
    out = io.StringIO()
    with RenderProgress(50, "drawing run.gif", delay=0.0, console=Console(file=out)) as progress:
        for _ in range(50):
            progress.advance()
        assert not progress.shown
    assert out.getvalue() == ""
    assert progress.done == 50


def test_a_short_rendering_stays_silent_even_on_a_terminal() -> None:
    out = io.StringIO()
    console = Console(file=out, force_terminal=True, width=80)
    with RenderProgress(50, "drawing run.gif", delay=60.0, console=console) as progress:
        for _ in range(50):
            progress.advance()
        assert not progress.shown
    assert out.getvalue() == ""


def test_a_long_rendering_on_a_terminal_shows_the_frames_then_goes() -> None:
    out = io.StringIO()
    console = Console(file=out, force_terminal=True, width=100)
    with RenderProgress(50, "drawing run.gif", delay=0.0, console=console) as progress:
        for _ in range(10):
            progress.advance()
        assert progress.shown
        assert progress.progress is not None
        assert progress.progress.tasks[0].completed == 10
    assert not progress.shown
    assert "drawing run.gif" in out.getvalue()
