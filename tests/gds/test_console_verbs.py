"""The console's verbs (issue #12): help for every verb, the dictionary browser, and a channel's
recent history as a sparkline; driven through :meth:`ConsoleState.execute` as the command line
does, rendered on a fixed-width rich console."""

from __future__ import annotations

import io
from collections.abc import Callable

import pytest
from prompt_toolkit.formatted_text import ANSI, fragment_list_to_text, to_formatted_text
from rich.console import Console

from fprimepy import EventRecord, Severity, Time, TlmRecord
from fprimepy.gds.completion import CommandCompleter
from fprimepy.gds.console import ConsoleState, Quit, RunSequence, Send
from fprimepy.gds.dictionary import Dictionary
from fprimepy.gds.history import ChannelHistory, HistoryView, sparkline
from fprimepy.gds.verbs import VERBS
from fprimepy.topology import load_topology
from tests.gds.gdskit import REF


@pytest.fixture(scope="module")
def ref_dict() -> Dictionary:
    return Dictionary.from_topology(load_topology(REF))


@pytest.fixture
def state(ref_dict: Dictionary) -> ConsoleState:
    return ConsoleState(ref_dict)


def rendered(renderable: object, width: int = 80) -> str:
    buffer = io.StringIO()
    Console(width=width, file=buffer, color_system=None).print(renderable)
    return buffer.getvalue()


def page(state: ConsoleState, width: int = 80) -> str:
    assert state.page is not None, rendered(state.status)
    return rendered(state.page.body, width)


# ---------------------------------------------------------------------- help
def test_help_filter_explains_the_verb(state: ConsoleState) -> None:
    assert state.execute("help filter") is True
    assert rendered(state.status) == (
        "filter component NAME.. | severity LEVEL | text WORDS.. | clear\n"
        "  Shows only some events in the event pane: those of the instances NAME.., those\n"
        "  of severity LEVEL or more severe (FATAL, WARNING_HI, WARNING_LO, COMMAND,\n"
        "  ACTIVITY_HI, ACTIVITY_LO, DIAGNOSTIC), or those whose name or text contains\n"
        "  WORDS (in any case). A filter replaces the one of its kind and keeps the\n"
        "  others; 'filter clear' (or 'filter' alone) shows every event again. The run\n"
        "  log keeps every event.\n"
        "  examples:\n"
        "    filter component signalGen counter\n"
        "    filter severity WARNING_LO\n"
        "    filter clear\n"
    )


def test_help_seq_explains_the_sequence_verb(state: ConsoleState) -> None:
    assert state.execute("help seq") is True
    assert rendered(state.status).startswith(
        "seq run FILE\n  Runs a sequence file: one command a line, each after a relative time\n"
    )


@pytest.mark.parametrize("verb", sorted(VERBS))
def test_every_verb_has_its_help_syntax_what_it_does_and_an_example(
    state: ConsoleState, verb: str
) -> None:
    assert state.execute(f"help {verb}") is True
    text = rendered(state.status)
    first = text.splitlines()[0]
    assert first == VERBS[verb].syntax and first.split()[0] == verb
    assert "unknown" not in text and len(VERBS[verb].details) > 40
    assert "  examples:\n    " + verb in text


def test_help_alone_lists_every_verb_then_the_commands(state: ConsoleState) -> None:
    assert state.execute("help") is True
    shown = page(state)
    assert shown.startswith(
        "verbs (help VERB for one):\n"
        "  help [VERB | COMMAND]  list the verbs and commands, or explain one\n"
        "  commands [PATTERN]     list the commands: opcodes, kinds, arguments\n"
        "  events [PATTERN]       list the events: ids, severities, arguments\n"
        "  channels [PATTERN]     list the telemetry channels: ids, types, updates\n"
        "  params [PATTERN]       list the parameters: ids, types, defaults\n"
        "  history [CHANNEL [N]]  a channel's recent values as a sparkline\n"
        "  filter component NAME.. | severity LEVEL | text WORDS.. | clear\n"
        "                         show only some events\n"
        "  seq run FILE           run a command sequence\n"
        "  clear                  clear the event pane\n"
        "  quit                   leave the console (also exit, Ctrl-C, Ctrl-D)\n"
        "commands (16; help COMMAND for one):\n"
        "  cmdDisp.CMD_CLEAR_TRACKING, cmdDisp.CMD_NO_OP, cmdDisp.CMD_NO_OP_STRING,\n"
    )
    assert "signalGen.SignalGen_Toggle" in shown


def test_help_of_an_unknown_word_suggests_the_closest_verb(state: ConsoleState) -> None:
    assert state.execute("help filtr") is False
    assert rendered(state.status) == "no verb or command 'filtr'; did you mean 'filter'?\n"
    assert state.execute("filtr component counter") is False  # not sent as a command
    assert "unknown verb or command 'filtr'; did you mean 'filter'?" in rendered(state.status)


# ---------------------------------------------------------------------- the dictionary browser
def test_channels_lists_the_ids_types_and_updates(state: ConsoleState) -> None:
    assert state.execute("channels signalGen") is True
    assert page(state) == (
        "channels matching 'signalGen': 4 of 14\n"
        "id      channel                type        update     description\n"
        "0x1000  signalGen.Output       F32         always\n"
        "0x1001  signalGen.Type         SignalType  on change\n"
        "0x1002  signalGen.Running      bool        on change\n"
        "0x1003  signalGen.MsgsDropped  U32         on change  Messages dropped by a full\n"
        "                                                      queue\n"
    )


def test_params_events_and_commands_are_listed_with_ids_and_types(state: ConsoleState) -> None:
    assert state.execute("params") is True
    assert page(state) == (
        "params: 3 of 3\n"
        "id      parameter            type  default\n"
        "0x1000  signalGen.FREQUENCY  F32   0.5\n"
        "0x1001  signalGen.AMPLITUDE  F32   1.0\n"
        "0x1200  counter.STEP         U32   1\n"
    )
    assert state.execute("events signalGen") is True
    assert page(state) == (
        "events matching 'signalGen': 3 of 33\n"
        "id      event                      severity     arguments\n"
        "0x1000  signalGen.SettingsChanged  ACTIVITY_HI  frequency: F32, amplitude: F32,\n"
        "                                                type: SignalType\n"
        "0x1001  signalGen.Toggled          ACTIVITY_HI  running: bool\n"
        "0x1002  signalGen.HandlerFault     WARNING_HI   handler: string size 80, error:\n"
        "                                                string size 80\n"
    )
    assert state.execute("events *Fault") is True  # a glob
    assert page(state).startswith("events matching '*Fault': 11 of 33\n")
    assert state.execute("commands counter.*") is True
    assert page(state) == (
        "commands matching 'counter.*': 3 of 16\n"
        "opcode  command                kind     arguments\n"
        "0x1200  counter.STEP_PRM_SET   set      val: U32\n"
        "0x1201  counter.STEP_PRM_SAVE  save     -\n"
        "0x1202  counter.Counter_Set    guarded  value: U32\n"
    )


def test_a_narrow_listing_puts_the_other_columns_under_the_name(state: ConsoleState) -> None:
    assert state.execute("channels signalGen.Output") is True
    assert page(state, 30) == (
        "channels matching\n"
        "  'signalGen.Output': 1 of 14\n"
        "id      channel\n"
        "        type  update\n"
        "        description\n"
        "0x1000  signalGen.Output\n"
        "        F32  always\n"
    )


def test_a_pattern_matching_nothing_is_refused_and_esc_like_verbs_close_the_page(
    state: ConsoleState,
) -> None:
    assert state.execute("channels nothing") is False
    assert rendered(state.status) == "no channels match 'nothing'\n"
    assert state.page is None
    assert state.execute("channels a b") is False
    assert state.execute("params") is True and state.page is not None
    assert state.execute("filter severity WARNING_HI") is True
    assert state.page is None  # a filter returns to the events


# ---------------------------------------------------------------------- history
def feed(state: ConsoleState) -> None:
    for i, v in enumerate([0, 1, 2, 3, 4, 5, 6, 7, 6, 5]):
        state.add_telemetry(TlmRecord(0x1200, "counter", "Count", Time(i), v))
    for i, f in enumerate([0.0, 0.5, 1.0, 0.5, 0.0, -0.5, -1.0, -0.5]):
        state.add_telemetry(TlmRecord(0x1000, "signalGen", "Output", Time(i, 500_000), f))


def test_history_draws_a_known_series_as_a_sparkline(state: ConsoleState) -> None:
    feed(state)
    assert state.execute("history counter.Count") is True
    assert rendered(state.status) == (
        "counter.Count (U32): last 10 value(s) over 9.0 s\n▁▂▃▄▅▆▇█▇▆\nmin 0  max 7  last 5\n"
    )
    assert state.execute("history signalGen.Output 4") is True
    assert rendered(state.status) == (
        "signalGen.Output (F32): last 4 value(s) over 3.0 s\n"
        "█▅▁▅\n"
        "min -1.000  max 0.000  last -0.500\n"  # the channel's format, {.3f}
    )


def test_history_follows_the_channel_and_fits_the_width(state: ConsoleState) -> None:
    feed(state)
    state.execute("history counter.Count")
    state.add_telemetry(TlmRecord(0x1200, "counter", "Count", Time(10), 14))
    assert rendered(state.status).splitlines()[1:] == ["▁▂▂▃▃▄▄▅▄▄█", "min 0  max 14  last 14"]
    assert "▂▃▂▁█" in rendered(state.status, 5).splitlines()  # the last 5, on their own scale


def test_history_alone_shows_a_sparkline_a_channel(state: ConsoleState) -> None:
    feed(state)
    assert state.execute("history") is True
    assert page(state) == (
        "counter.Count    ▁▂▃▄▅▆▇█▇▆                                                    5\n"
        "signalGen.Output ▅▆█▆▅▃▁▃                                                 -0.500\n"
    )


def test_history_of_an_unknown_channel_or_a_bad_count_is_refused(state: ConsoleState) -> None:
    assert state.execute("history counter.Cont") is False
    assert rendered(state.status) == "no channel 'counter.Cont'; did you mean 'counter.Count'?\n"
    assert state.execute("history counter.Count x") is False
    assert state.execute("history signalGen.Type") is True  # known, no values yet
    assert rendered(state.status) == "signalGen.Type (SignalType): no values yet\n"


def test_the_ring_buffer_keeps_the_last_values_of_each_channel() -> None:
    history = ChannelHistory(size=5)
    for i in range(12):
        history.add(TlmRecord(1, "a", "X", Time(i), i))
    assert [v for _, v in history.series("a.X")] == [7, 8, 9, 10, 11]
    assert history.names() == ["a.X"] and "a.X" in history
    assert rendered(HistoryView(history, "a.X")).splitlines()[1] == "▁▃▅▆█"
    assert sparkline([2.0, 2.0]) == "▄▄" and sparkline([]) == ""


def test_a_string_channel_shows_its_last_values_as_text() -> None:
    history = ChannelHistory()
    for i, region in enumerate(["porch", "hall", "kitchen"]):
        history.add(TlmRecord(1, "executor", "CurrentRegion", Time(i), region))
    assert rendered(HistoryView(history, "executor.CurrentRegion")) == (
        "executor.CurrentRegion: last 3 value(s)\n  porch\n  hall\n  kitchen\n"
    )


# ---------------------------------------------------------------------- the command line
def test_execute_hands_commands_sequences_and_quitting_to_the_app(state: ConsoleState) -> None:
    sent = state.execute("counter.Counter_Set 7")
    assert isinstance(sent, Send) and sent.definition.name == "counter.Counter_Set"
    assert sent.values == [7]
    assert state.execute("seq run plan.seq") == RunSequence("plan.seq")
    assert state.execute("seq plan.seq") is False
    assert isinstance(state.execute("quit"), Quit) and isinstance(state.execute("exit"), Quit)
    assert state.execute("   ") is True
    state.note("a note")
    assert state.execute("clear") is True and not state.lines


def test_completion_offers_the_new_verbs_and_their_words(ref_dict: Dictionary) -> None:
    c = CommandCompleter(ref_dict)
    assert [v for v, _ in c.candidates("h")] == ["help", "history"]
    assert [v for v, _ in c.candidates("help fi")] == ["filter"]
    assert [v for v, _ in c.candidates("channels sig")] == ["signalGen"]
    assert [v for v, _ in c.candidates("params c")] == ["counter"]
    assert [v for v, _ in c.candidates("history signalGen.O")] == ["signalGen.Output"]
    assert [v for v, _ in c.candidates("events counter.C")] == ["counter.CountSet"]


# ---------------------------------------------------------------------- the full-screen app
class FakeGround:
    """Just what :class:`ConsoleApp` asks of a ground: a dictionary and the listeners."""

    def __init__(self, dictionary: Dictionary) -> None:
        self.dictionary = dictionary
        self.events: list[Callable[[EventRecord], None]] = []
        self.telemetry: list[Callable[[TlmRecord], None]] = []

    def on_event(self, callback: Callable[[EventRecord], None]) -> None:
        self.events.append(callback)

    def on_telemetry(self, callback: Callable[[TlmRecord], None]) -> None:
        self.telemetry.append(callback)


def plain_ansi(text: ANSI) -> str:
    return fragment_list_to_text(to_formatted_text(text))


async def test_the_app_wraps_events_and_pages_listings_until_esc(ref_dict: Dictionary) -> None:
    import asyncio

    from prompt_toolkit.application import create_app_session
    from prompt_toolkit.input import create_pipe_input
    from prompt_toolkit.output import DummyOutput

    from fprimepy.gds.console import ConsoleApp

    long = "Transition from state 3 (region up; actions attack) to state 7 (region porch)"
    with create_pipe_input() as keyboard, create_app_session(input=keyboard, output=DummyOutput()):
        ground = FakeGround(ref_dict)
        app = ConsoleApp(ground)
        event = EventRecord(
            1, "executor", "SHOW_TRANSITION", Severity.ACTIVITY_HI, Time(2), (), long
        )
        ground.events[0](event)
        ground.telemetry[0](TlmRecord(0x1000, "signalGen", "Output", Time(2), 1.0))
        # before the first repaint the panes assume 80 and 58 columns
        assert plain_ansi(app._events_text()).splitlines() == [
            "2.000000 ACTIVITY_HI executor.SHOW_TRANSITION: Transition from state 3 (region",
            "                                               up; actions attack) to state 7",
            "                                               (region porch)",
        ]
        assert plain_ansi(app._tlm_text()).splitlines()[1] == "signalGen.Output  1.000  2.000000"
        task = asyncio.create_task(app.run())

        async def until(check: Callable[[], bool]) -> None:
            for _ in range(300):
                if check():
                    return
                await asyncio.sleep(0.01)
            raise AssertionError("the console did not get there")

        keyboard.send_text("channels signalGen\r")
        await until(lambda: app.state.page is not None)
        assert "0x1000  signalGen.Output" in plain_ansi(app._page_text())
        keyboard.send_text("\x1b")  # Esc (after the escape-sequence timeout)
        await until(lambda: app.state.page is None)
        keyboard.send_text("events\r")  # longer than the screen (DummyOutput: 40 rows)
        await until(lambda: app.state.page is not None)
        keyboard.send_text("\x1b[6~")  # PageDown scrolls the page, not the events
        await until(lambda: app.state.page is not None and app.state.page.scroll > 0)
        assert app.state.scroll == 0
        keyboard.send_text("filter clear\r")  # any other verb returns to the events
        await until(lambda: app.state.page is None)
        keyboard.send_text("quit\r")
        await asyncio.wait_for(task, 5)
