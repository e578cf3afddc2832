"""The console fits the terminal: long events wrap under their message, telemetry values are
written by their types and wrap instead of being cut (issue #12)."""

from __future__ import annotations

import enum
import io
import struct

import pytest
from rich.console import Console

from fprimepy import EventRecord, Severity, Time, TlmRecord
from fprimepy.core.types import F32, F64, U32, String
from fprimepy.gds.console import ConsoleState
from fprimepy.gds.dictionary import Dictionary
from fprimepy.gds.panes import TelemetryPane
from fprimepy.gds.records import EventLine, value_text, wrap_hanging
from fprimepy.topology import load_topology
from tests.gds.gdskit import REF

TRANSITION = (
    "Transition from state 3 (region up; actions attack) to state 7 (region porch; actions "
    "pickup radio) === @Sensor: hazard[0] person[1] fire[0]; @Action: attack[0] pickup[1] "
    "radio[1]; @Customs: carrying[1]; @Region: p12(porch)"
)


@pytest.fixture(scope="module")
def ref_dict() -> Dictionary:
    return Dictionary.from_topology(load_topology(REF))


def rendered(renderable: object, width: int = 80) -> str:
    buffer = io.StringIO()
    Console(width=width, file=buffer, color_system=None).print(renderable)
    return buffer.getvalue()


def transition() -> EventRecord:
    return EventRecord(
        0x2005,
        "resCapExecutor",
        "SHOW_TRANSITION",
        Severity.ACTIVITY_HI,
        Time(12, 300_000),
        ("RescueMission", 7, TRANSITION),
        TRANSITION,
    )


def test_a_long_show_transition_wraps_at_80_columns_under_its_message() -> None:
    assert rendered(EventLine(transition())) == (
        "12.300000 ACTIVITY_HI resCapExecutor.SHOW_TRANSITION: Transition from state 3\n"
        "                      (region up; actions attack) to state 7 (region porch;\n"
        "                      actions pickup radio) === @Sensor: hazard[0] person[1]\n"
        "                      fire[0]; @Action: attack[0] pickup[1] radio[1]; @Customs:\n"
        "                      carrying[1]; @Region: p12(porch)\n"
    )


@pytest.mark.parametrize("width", [30, 46, 80, 120, 200])
def test_every_word_of_the_event_is_on_the_screen_at_any_width(width: int) -> None:
    full = f"12.300000 ACTIVITY_HI resCapExecutor.SHOW_TRANSITION: {TRANSITION}"
    out = rendered(EventLine(transition()), width)
    assert all(len(line) <= width for line in out.splitlines())
    assert "…" not in out
    # only line breaks and indentation are added (a name wider than the line breaks after its
    # instance: resCapExecutor. / SHOW_TRANSITION:)
    assert "".join(out.split()) == "".join(full.split())
    if width >= 80:
        assert out.split() == full.split()


def test_room_for_the_message_beside_the_name_or_under_the_name() -> None:
    event = transition()
    assert event_indent(event, 80) == 22  # 25 columns beside the name is too few: under the name
    assert event_indent(event, 120) == len("12.300000 ACTIVITY_HI resCapExecutor.SHOW_TRANSITION: ")
    short = EventRecord(1, "counter", "CountSet", Severity.ACTIVITY_HI, Time(1), (7,), "Count")
    assert event_indent(short, 80) == len("1.000000 ACTIVITY_HI counter.CountSet: ")


def event_indent(record: EventRecord, width: int) -> int:
    return EventLine(record).indent(width)


def test_the_event_pane_shows_the_last_lines_wrapped(ref_dict: Dictionary) -> None:
    state = ConsoleState(ref_dict)
    state.add_event(
        EventRecord(
            0x1201, "counter", "CountSet", Severity.ACTIVITY_HI, Time(11), (7,), "Count set to 7"
        )
    )
    state.add_event(transition())
    state.note("> counter.Counter_Set 7", "bold cyan")
    assert [line.plain for line in state.screen(8, 80)] == [
        "11.000000 ACTIVITY_HI counter.CountSet: Count set to 7",
        "12.300000 ACTIVITY_HI resCapExecutor.SHOW_TRANSITION: Transition from state 3",
        "                      (region up; actions attack) to state 7 (region porch;",
        "                      actions pickup radio) === @Sensor: hazard[0] person[1]",
        "                      fire[0]; @Action: attack[0] pickup[1] radio[1]; @Customs:",
        "                      carrying[1]; @Region: p12(porch)",
        "> counter.Counter_Set 7",
    ]
    assert [line.plain for line in state.screen(3, 80)] == [
        "                      fire[0]; @Action: attack[0] pickup[1] radio[1]; @Customs:",
        "                      carrying[1]; @Region: p12(porch)",
        "> counter.Counter_Set 7",
    ]
    state.scroll = 1  # back one entry
    assert state.screen(1, 80)[0].plain == "                      carrying[1]; @Region: p12(porch)"


def test_wrapping_folds_a_word_wider_than_the_line_and_keeps_leading_spaces() -> None:
    from rich.text import Text

    lines = wrap_hanging(Text("  abc averyveryverylongword x"), 10, 2)
    assert [t.plain for t in lines] == ["  abc", "  averyver", "  yverylon", "  gword x"]
    assert [t.plain for t in wrap_hanging(Text(""), 10, 2)] == [""]


class Mode(enum.IntEnum):
    OFF = 0
    ON = 1


F32_TENTH = struct.unpack(">f", struct.pack(">f", 0.1))[0]


@pytest.mark.parametrize(
    ("value", "annotation", "fmt", "shown"),
    [
        (1.0, F32, None, "1.0"),
        (F32_TENTH, F32, None, "0.1"),  # 7 significant digits: no float32 noise
        (1 / 3, F32, None, "0.3333333"),
        (1 / 3, F64, None, "0.333333333333"),
        (2 / 3, F32, "{.3f}", "0.667"),  # the channel's format
        (3, F32, None, "3.0"),
        (42, U32, None, "42"),
        (42, U32, "{x}", "2a"),
        (True, bool, None, "true"),
        (False, bool, None, "false"),
        (Mode.ON, Mode, None, "ON"),
        (
            "a string of forty characters, all shown",
            String[40],
            None,
            "a string of forty characters, all shown",
        ),
        ([1.5, 2.0], None, None, "[1.5, 2.0]"),
    ],
)
def test_telemetry_values_are_written_by_their_type(
    value: object, annotation: object, fmt: str | None, shown: str
) -> None:
    assert value_text(value, annotation, fmt) == shown


def tlm(ref_dict: Dictionary) -> dict[str, TlmRecord]:
    signal_type = ref_dict.channels["signalGen.Type"].type
    return {
        "counter.Count": TlmRecord(0x1200, "counter", "Count", Time(2), 42),
        "signalGen.Output": TlmRecord(0x1000, "signalGen", "Output", Time(3), 2 / 3),
        "signalGen.Running": TlmRecord(0x1002, "signalGen", "Running", Time(1), True),
        "signalGen.Type": TlmRecord(0x1001, "signalGen", "Type", Time(1), signal_type(1)),
        "executor.Note": TlmRecord(
            0x2001,
            "executor",
            "Note",
            Time(4),
            "Transition from state 3 (region up; actions attack) to state 7 (region porch)",
        ),
    }


def test_the_telemetry_pane_at_80_columns(ref_dict: Dictionary) -> None:
    assert rendered(TelemetryPane(tlm(ref_dict), ref_dict.channels), 80) == (
        "channel             value  time\n"
        "counter.Count          42  2.000000\n"
        "executor.Note              4.000000\n"
        "  Transition from state 3 (region up; actions attack) to state 7 (region porch)\n"
        "signalGen.Output    0.667  3.000000\n"
        "signalGen.Running    true  1.000000\n"
        "signalGen.Type     SQUARE  1.000000\n"
    )


def test_the_telemetry_pane_drops_the_time_then_the_columns_never_an_ellipsis(
    ref_dict: Dictionary,
) -> None:
    assert rendered(TelemetryPane(tlm(ref_dict), ref_dict.channels), 30) == (
        "channel             value\n"
        "counter.Count          42\n"
        "executor.Note\n"
        "  Transition from state 3\n"
        "  (region up; actions attack)\n"
        "  to state 7 (region porch)\n"
        "signalGen.Output    0.667\n"
        "signalGen.Running    true\n"
        "signalGen.Type     SQUARE\n"
    )
    narrow = rendered(TelemetryPane(tlm(ref_dict), ref_dict.channels), 20)
    assert narrow.splitlines()[:3] == ["counter.Count     42", "executor.Note", "  Transition from"]
    assert "signalGen.Output\n  0.667\n" in narrow
    assert "…" not in narrow
