"""The interactive ground console: a live event pane, a telemetry pane and a command line.

Built on prompt_toolkit (a full-screen :class:`~prompt_toolkit.application.Application` sharing
the runtime's asyncio loop) with rich rendering the panes. The command line completes command
names, console verbs and enum/bool argument values (Tab), keeps a history (Up/Down), explains a bad
command in place (the line, a caret under the bad word, and why) before anything is sent, and
shows each command's response when it arrives. Events wrap at the pane's width, continuation lines
under the message; telemetry values are written by their types (:mod:`fprimepy.gds.panes`).
PageUp/PageDown scroll the event pane back. What the panes show, and the verbs, live in
:class:`~fprimepy.gds.state.ConsoleState` (testable without a terminal).

Console verbs (:mod:`fprimepy.gds.verbs`; ``help VERB`` explains one): ``help [VERB | COMMAND]``,
``commands|events|channels|params [PATTERN]`` (the dictionary browser, :mod:`fprimepy.gds.browser`:
a page in place of the panes, Esc returns), ``history [CHANNEL [N]]`` (sparklines,
:mod:`fprimepy.gds.history`), ``filter component NAME.. | severity LEVEL | text WORDS.. | clear``,
``seq run FILE``, ``clear``, ``quit``.
"""

from __future__ import annotations

import asyncio
import io
from typing import Any

from prompt_toolkit.application import Application
from prompt_toolkit.buffer import Buffer
from prompt_toolkit.filters import Condition
from prompt_toolkit.formatted_text import ANSI
from prompt_toolkit.history import InMemoryHistory
from prompt_toolkit.key_binding import KeyBindings, KeyPressEvent
from prompt_toolkit.layout import (
    DynamicContainer,
    Float,
    FloatContainer,
    HSplit,
    Layout,
    VSplit,
    Window,
)
from prompt_toolkit.layout.controls import FormattedTextControl
from prompt_toolkit.layout.dimension import Dimension
from prompt_toolkit.layout.menus import CompletionsMenu
from prompt_toolkit.widgets import Frame, TextArea
from rich.console import Console, RenderableType
from rich.text import Text

from fprimepy.core.fw import CmdResponse
from fprimepy.errors import InputError
from fprimepy.gds.codec import encode_args
from fprimepy.gds.completion import CommandCompleter
from fprimepy.gds.dictionary import CommandDef
from fprimepy.gds.runlog import RunLog
from fprimepy.gds.sequence import load_sequence, run_sequence
from fprimepy.gds.state import ConsoleState, Outcome, Page, Quit, RunSequence, Send

__all__ = (
    "ConsoleApp",
    "ConsoleState",
    "Outcome",
    "Page",
    "Quit",
    "RunSequence",
    "Send",
    "render_lines",
    "to_ansi",
)

TLM_WIDTH = 58
STATUS_ROWS = 6


def to_ansi(renderable: RenderableType, width: int, *, wrap: bool = False) -> str:
    """``renderable`` as ANSI text ``width`` columns wide (rich renders, prompt_toolkit shows);
    lines longer than ``width`` are cut, or folded with ``wrap``."""
    buf = io.StringIO()
    console = Console(
        file=buf, force_terminal=True, color_system="standard", width=width, highlight=False
    )
    if wrap:
        console.print(renderable, end="")
    else:
        console.print(renderable, end="", no_wrap=True, overflow="crop")
    return buf.getvalue()


def render_lines(renderable: RenderableType, width: int) -> list[str]:
    """``renderable`` as plain lines ``width`` columns wide (what a page scrolls through)."""
    return to_ansi(renderable, width, wrap=True).split("\n")


class ConsoleApp:
    """The full-screen console on a :class:`~fprimepy.gds.ground.Ground`."""

    def __init__(
        self, ground: Any, *, title: str = "fprimepy gds", log: RunLog | None = None
    ) -> None:
        self.ground = ground
        self.state = ConsoleState(ground.dictionary, log)
        self.title = title
        self._tasks: set[asyncio.Task[None]] = set()
        ground.on_event(self.state.add_event)
        ground.on_telemetry(self.state.add_telemetry)

        self.events_control = FormattedTextControl(self._events_text)
        self.events_window = Window(self.events_control, wrap_lines=False)
        self.tlm_window = Window(FormattedTextControl(self._tlm_text), wrap_lines=False)
        self.page_window = Window(FormattedTextControl(self._page_text), wrap_lines=False)
        self.status_window = Window(
            FormattedTextControl(lambda: ANSI(self._status_ansi())),
            height=self._status_height,
            wrap_lines=True,
        )
        self.input = TextArea(
            prompt="cmd> ",
            multiline=False,
            completer=CommandCompleter(ground.dictionary),
            complete_while_typing=False,
            history=InMemoryHistory(),
            accept_handler=self._accept,
        )
        panes = VSplit(
            [
                Frame(
                    self.events_window,
                    title=self._events_title,
                    width=Dimension(min=40, weight=3),
                ),
                Frame(
                    self.tlm_window,
                    title="Telemetry",
                    width=Dimension(min=30, max=TLM_WIDTH + 2, weight=2),
                ),
            ]
        )
        page = Frame(self.page_window, title=self._page_title)
        body = HSplit(
            [
                DynamicContainer(lambda: page if self.state.page is not None else panes),
                self.status_window,
                self.input,
            ]
        )
        root = FloatContainer(
            body,
            floats=[Float(xcursor=True, ycursor=True, content=CompletionsMenu(max_height=8))],
        )
        self.application: Application[None] = Application(
            layout=Layout(root, focused_element=self.input),
            key_bindings=self._keys(),
            full_screen=True,
            min_redraw_interval=0.05,
        )
        self.state.changed = self.application.invalidate

    # ------------------------------------------------------------------ rendering
    def _width(self) -> int:
        info = self.status_window.render_info  # None before the first repaint
        return info.window_width if info is not None else self.application.output.get_size().columns

    def _status_ansi(self) -> str:
        return to_ansi(self.state.status, self._width(), wrap=True)

    def _status_height(self) -> Dimension:
        """As tall as the status is (at least :data:`STATUS_ROWS`), at most half the screen."""
        rows = self.application.output.get_size().rows
        needed = self._status_ansi().count("\n") + 1
        return Dimension.exact(max(STATUS_ROWS, min(needed, rows // 2)))

    def _events_title(self) -> str:
        extra = (
            f" filter: {self.state.filter.describe()}"
            if self.state.filter.describe() != "none"
            else ""
        )
        back = f" (scrolled back {self.state.scroll})" if self.state.scroll else ""
        return f"Events{extra}{back}"

    def _page_title(self) -> str:
        page = self.state.page
        return f"{page.title} (Esc returns to the events)" if page is not None else ""

    def _events_text(self) -> ANSI:
        info = self.events_window.render_info
        rows = info.window_height if info is not None else 20
        width = info.window_width if info is not None else 80
        lines = self.state.screen(rows, width)
        return ANSI("\n".join(to_ansi(t, width) for t in lines))

    def _tlm_text(self) -> ANSI:
        info = self.tlm_window.render_info
        width = info.window_width if info is not None else TLM_WIDTH
        return ANSI(to_ansi(self.state.telemetry_pane(), width))

    def _page_lines(self) -> tuple[list[str], int]:
        page = self.state.page
        info = self.page_window.render_info
        rows = info.window_height if info is not None else 20
        width = info.window_width if info is not None else 80
        if page is None:
            return [], rows
        lines = render_lines(page.body, width)
        page.scroll = max(0, min(page.scroll, len(lines) - rows))
        return lines, rows

    def _page_text(self) -> ANSI:
        lines, rows = self._page_lines()
        page = self.state.page
        start = page.scroll if page is not None else 0
        return ANSI("\n".join(lines[start : start + rows]))

    def _scroll(self, pages: int) -> None:
        page = self.state.page
        if page is not None:
            lines, rows = self._page_lines()
            page.scroll = max(0, min(page.scroll + pages * max(1, rows - 1), len(lines) - rows))
        else:
            info = self.events_window.render_info
            step = info.window_height if info else 10
            self.state.scroll = max(0, min(len(self.state.lines), self.state.scroll + pages * step))
        self.application.invalidate()

    def _keys(self) -> KeyBindings:
        kb = KeyBindings()

        @kb.add("c-c")
        @kb.add("c-d")
        def _quit(event: KeyPressEvent) -> None:
            event.app.exit()

        @kb.add("pageup")
        def _back(event: KeyPressEvent) -> None:
            self._scroll(+1 if self.state.page is None else -1)

        @kb.add("pagedown")
        def _forward(event: KeyPressEvent) -> None:
            self._scroll(-1 if self.state.page is None else +1)

        @kb.add("escape", filter=Condition(lambda: self.state.page is not None))
        def _close(event: KeyPressEvent) -> None:  # only over a page: Esc-b ... still edit
            self.state.close_page()

        return kb

    # ------------------------------------------------------------------ input
    def _accept(self, buffer: Buffer) -> bool:
        # True keeps a refused line in the input, to be corrected
        return not self.execute(buffer.text)

    def execute(self, line: str) -> bool:
        """Run one console line (a verb or a command); ``False`` if it was refused."""
        outcome = self.state.execute(line)
        if isinstance(outcome, Quit):
            self.application.exit()
        elif isinstance(outcome, Send):
            self._spawn(self._send(outcome.definition, outcome.values))
        elif isinstance(outcome, RunSequence):
            self._spawn(self._run_sequence(outcome.path))
        else:
            return outcome
        return True

    def _spawn(self, coro: Any) -> None:
        task = asyncio.get_running_loop().create_task(coro)
        self._tasks.add(task)
        task.add_done_callback(self._tasks.discard)

    async def _send(self, definition: CommandDef, values: list[Any]) -> None:
        shown = " ".join(str(getattr(v, "name", v)) for v in values)
        self.state.note(f"> {definition.name} {shown}".rstrip(), "bold cyan")
        self.state.status = Text(f"sent {definition.name}; waiting for its response")
        at = self.ground.now()
        try:
            response: CmdResponse = await self.ground.send_encoded(
                definition, encode_args(definition, values)
            )
        except (TimeoutError, ConnectionError) as exc:
            self.state.status = Text(f"{definition.name}: {exc}", style="red")
            self.state.changed()
            if self.state.log is not None:
                self.state.log.command(definition.name, values, None, at)
            return
        style = "bold green" if response is CmdResponse.OK else "bold red"
        self.state.note(f"< {definition.name}: {response.name}", style)
        self.state.status = Text(f"{definition.name}: {response.name}", style=style)
        if self.state.log is not None:
            self.state.log.command(definition.name, values, response, at)
        self.state.changed()

    async def _run_sequence(self, path: str) -> None:
        try:
            sequence = load_sequence(path, self.ground.dictionary)
        except InputError as exc:
            self.state.status = Text(exc.context(), style="red")
            self.state.changed()
            return
        self.state.note(f"sequence {path}: {len(sequence)} command(s)")

        def step(s: Any, response: CmdResponse, at: float) -> None:
            if self.state.log is not None:
                self.state.log.command(s.command.name, list(s.values), response, at)
            self.state.note(f"  {path}:{s.line} {s.command.name}: {response.name}")

        result = await run_sequence(sequence, self.ground, on_step=step)
        failed = result.failed
        if failed is None:
            self.state.status = Text(
                f"sequence {path} done: {len(sequence)} command(s) OK", style="green"
            )
        else:
            self.state.status = Text(
                f"sequence {path} stopped at line {failed[0].line}: {failed[1].name}", style="red"
            )
        self.state.changed()

    async def _watch_link(self, closed: asyncio.Event) -> None:
        await closed.wait()
        self.state.status = Text(
            "the deployment closed the ground link (quit to leave)", style="bold red"
        )
        self.state.note("-- ground link closed --", "bold red")

    async def run(self) -> None:
        closed = getattr(self.ground, "closed", None)
        if isinstance(closed, asyncio.Event):
            self._spawn(self._watch_link(closed))
        try:
            await self.application.run_async()
        finally:
            for task in list(self._tasks):
                task.cancel()
            if self._tasks:
                await asyncio.gather(*self._tasks, return_exceptions=True)
