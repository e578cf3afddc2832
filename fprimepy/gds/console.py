"""The interactive ground console: a live event pane, a telemetry table and a command line.

Built on prompt_toolkit (a full-screen :class:`~prompt_toolkit.application.Application` sharing
the runtime's asyncio loop) with rich rendering the panes. The command line completes command
names, console verbs and enum/bool argument values (Tab), keeps a history (Up/Down), explains a bad
command in place (the line, a caret under the bad word, and why) before anything is sent, and
shows each command's response when it arrives. PageUp/PageDown scroll the event pane back.

Console verbs: ``help [COMMAND]``, ``filter component NAME.. | severity LEVEL | text WORD |
clear``, ``seq run FILE``, ``clear``, ``quit``.
"""

from __future__ import annotations

import asyncio
import io
from collections import deque
from collections.abc import Callable
from typing import Any

from prompt_toolkit.application import Application
from prompt_toolkit.buffer import Buffer
from prompt_toolkit.formatted_text import ANSI
from prompt_toolkit.history import InMemoryHistory
from prompt_toolkit.key_binding import KeyBindings, KeyPressEvent
from prompt_toolkit.layout import Float, FloatContainer, HSplit, Layout, VSplit, Window
from prompt_toolkit.layout.controls import FormattedTextControl
from prompt_toolkit.layout.dimension import Dimension
from prompt_toolkit.layout.menus import CompletionsMenu
from prompt_toolkit.widgets import Frame, TextArea
from rich.console import Console, RenderableType
from rich.table import Table
from rich.text import Text

from fprimepy.core.events import python_format
from fprimepy.core.fw import CmdResponse, EventRecord, Severity, TlmRecord
from fprimepy.errors import InputError
from fprimepy.gds.codec import convert_argument, encode_args, split_arguments
from fprimepy.gds.completion import VERBS, CommandCompleter
from fprimepy.gds.dictionary import CommandDef, Dictionary
from fprimepy.gds.records import event_text, time_text
from fprimepy.gds.runlog import EventFilter, RunLog
from fprimepy.gds.sequence import load_sequence, run_sequence

__all__ = ("ConsoleApp", "ConsoleState", "to_ansi")

HISTORY = 10_000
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


class ConsoleState:
    """What the console shows, independent of the terminal: testable on its own."""

    def __init__(self, dictionary: Dictionary, log: RunLog | None = None) -> None:
        self.dictionary = dictionary
        self.log = log
        self.lines: deque[tuple[EventRecord | None, Text]] = deque(maxlen=HISTORY)
        self.telemetry: dict[str, TlmRecord] = {}
        self.filter = EventFilter()
        self.scroll = 0
        self.status: Text = Text("Tab completes, 'help' lists commands, PageUp scrolls back.")
        self.changed: Callable[[], None] = lambda: None

    # ------------------------------------------------------------------ records
    def add_event(self, record: EventRecord) -> None:
        self.lines.append((record, event_text(record, date=False)))
        if self.log is not None:
            self.log.event(record)
        self.changed()

    def add_telemetry(self, record: TlmRecord) -> None:
        self.telemetry[record.qualified_name] = record
        if self.log is not None:
            self.log.telemetry(record)
        self.changed()

    def note(self, text: Text | str, style: str = "bold magenta") -> None:
        line = text if isinstance(text, Text) else Text(text, style=style)
        self.lines.append((None, line))
        self.changed()

    def visible(self, rows: int) -> list[Text]:
        shown = [t for r, t in self.lines if r is None or self.filter.accepts(r)]
        end = max(0, len(shown) - self.scroll)
        return shown[max(0, end - rows) : end]

    def telemetry_table(self) -> Table:
        table = Table(box=None, pad_edge=False, expand=True, show_edge=False)
        table.add_column("channel", style="bold", no_wrap=True)
        table.add_column("value", justify="right", no_wrap=True)
        table.add_column("time", style="dim", no_wrap=True)
        for name in sorted(self.telemetry):
            record = self.telemetry[name]
            definition = self.dictionary.channels.get(name)
            value = getattr(record.value, "name", record.value)
            if definition is not None and definition.format and not isinstance(value, str):
                try:
                    shown = python_format(definition.format).format(value)
                except (ValueError, TypeError):
                    shown = str(value)
            else:
                shown = str(value)
            table.add_row(name, shown, time_text(record.time, date=False))
        return table

    # ------------------------------------------------------------------ the command line
    def explain(self, line: str, col: int, message: str) -> None:
        """Show a bad command in place: the line, a caret under column ``col``, and why."""
        text = Text()
        text.append("cmd> " + line + "\n")
        text.append(" " * (col - 1 + 5) + "^ ", style="bold red")
        text.append(message, style="red")
        self.status = text
        self.changed()

    def parse(self, line: str) -> tuple[CommandDef, list[Any]] | None:
        """The command and values of a command line, or ``None`` (explained in the status)."""
        try:
            tokens = split_arguments(line)
        except ValueError as exc:
            self.explain(line, int(exc.args[1]) + 1, "unterminated string")
            return None
        name = tokens[0]
        try:
            definition = self.dictionary.command(name.text)
        except InputError as exc:
            self.explain(line, name.col, exc.message)
            return None
        values_tokens = tokens[1:]
        if len(values_tokens) != len(definition.args):
            col = (
                values_tokens[len(definition.args)].col
                if len(values_tokens) > len(definition.args)
                else len(line.rstrip()) + 1
            )
            self.explain(
                line,
                col,
                f"takes {len(definition.args)} argument(s), got {len(values_tokens)}: "
                f"{definition.signature}",
            )
            return None
        values = []
        for arg, token in zip(definition.args, values_tokens, strict=True):
            try:
                values.append(convert_argument(arg, token.text))
            except ValueError as exc:
                self.explain(line, token.col, str(exc))
                return None
        return definition, values

    def help(self, name: str | None) -> None:
        text = Text()
        if name is None:
            text.append("commands: ", style="bold")
            text.append(", ".join(sorted(self.dictionary.commands)))
            text.append("\nverbs: ", style="bold")
            text.append(", ".join(VERBS))
        else:
            try:
                definition = self.dictionary.command(name)
            except InputError as exc:
                self.status = Text(exc.message, style="red")
                self.changed()
                return
            text.append(definition.signature, style="bold")
            text.append(f"  opcode {definition.opcode:#x}, {definition.kind}")
            if definition.description:
                text.append(f"\n  {definition.description}")
            for arg in definition.args:
                text.append(f"\n  {arg.name}: {arg.type_name}")
                enum_type = arg.enum
                if enum_type is not None:
                    text.append(" = " + " | ".join(m.name for m in enum_type), style="cyan")
        self.status = text
        self.changed()

    def set_filter(self, words: list[str]) -> None:
        if not words or words[0] == "clear":
            self.filter = EventFilter()
        elif words[0] == "component":
            unknown = [
                w
                for w in words[1:]
                if not any(e.startswith(w + ".") for e in self.dictionary.events)
            ]
            if unknown or len(words) < 2:
                self.status = Text(
                    f"no component {unknown[0]!r}" if unknown else "filter component NAME..",
                    style="red",
                )
                self.changed()
                return
            self.filter.components = set(words[1:])
        elif words[0] == "severity" and len(words) == 2:
            level = Severity.__members__.get(words[1].upper())
            if level is None:
                self.status = Text(
                    f"no severity {words[1]!r}; one of " + ", ".join(Severity.__members__),
                    style="red",
                )
                self.changed()
                return
            self.filter.severity = level
        elif words[0] == "text" and len(words) >= 2:
            self.filter.search = " ".join(words[1:])
        else:
            self.status = Text(VERBS["filter"], style="red")
            self.changed()
            return
        self.scroll = 0
        self.status = Text(f"filter: {self.filter.describe()}")
        self.changed()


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
        self.status_window = Window(
            FormattedTextControl(
                lambda: ANSI(to_ansi(self.state.status, self._width(), wrap=True))
            ),
            height=Dimension.exact(STATUS_ROWS),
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
        body = HSplit(
            [
                VSplit(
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
                ),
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
        return info.window_width if info is not None else 100

    def _events_title(self) -> str:
        extra = (
            f" filter: {self.state.filter.describe()}"
            if self.state.filter.describe() != "none"
            else ""
        )
        back = f" (scrolled back {self.state.scroll})" if self.state.scroll else ""
        return f"Events{extra}{back}"

    def _events_text(self) -> ANSI:
        info = self.events_window.render_info
        rows = info.window_height if info is not None else 20
        width = info.window_width if info is not None else 80
        lines = self.state.visible(rows)
        return ANSI("\n".join(to_ansi(t, width) for t in lines))

    def _tlm_text(self) -> ANSI:
        info = self.tlm_window.render_info
        width = info.window_width if info is not None else TLM_WIDTH
        return ANSI(to_ansi(self.state.telemetry_table(), width))

    def _keys(self) -> KeyBindings:
        kb = KeyBindings()

        @kb.add("c-c")
        @kb.add("c-d")
        def _quit(event: KeyPressEvent) -> None:
            event.app.exit()

        @kb.add("pageup")
        def _back(event: KeyPressEvent) -> None:
            info = self.events_window.render_info
            self.state.scroll = min(
                len(self.state.lines), self.state.scroll + (info.window_height if info else 10)
            )
            self.application.invalidate()

        @kb.add("pagedown")
        def _forward(event: KeyPressEvent) -> None:
            info = self.events_window.render_info
            self.state.scroll = max(0, self.state.scroll - (info.window_height if info else 10))
            self.application.invalidate()

        return kb

    # ------------------------------------------------------------------ input
    def _accept(self, buffer: Buffer) -> bool:
        # True keeps a refused line in the input, to be corrected
        return not self.execute(buffer.text)

    def execute(self, line: str) -> bool:
        """Run one console line (a verb or a command); ``False`` if it was refused."""
        line = line.strip()
        if not line:
            return True
        words = line.split()
        verb = words[0]
        if verb in ("quit", "exit"):
            self.application.exit()
        elif verb == "help":
            self.state.help(words[1] if len(words) > 1 else None)
        elif verb == "filter":
            self.state.set_filter(words[1:])
        elif verb == "clear":
            self.state.lines.clear()
            self.state.scroll = 0
            self.state.changed()
        elif verb == "seq":
            if len(words) != 3 or words[1] != "run":
                self.state.explain(line, 1, VERBS["seq"])
                return False
            self._spawn(self._run_sequence(words[2]))
        else:
            parsed = self.state.parse(line)
            if parsed is None:
                return False
            self._spawn(self._send(*parsed))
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
