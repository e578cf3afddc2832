"""Command-line values and downlink records: conversion, ranges, and packets back to records."""

from __future__ import annotations

import pytest

from fprimepy import F32, I8, U8, U32, EventRecord, Severity, String, Time, TlmRecord
from fprimepy.components.demo import SignalType
from fprimepy.gds.codec import (
    convert_argument,
    decode_event,
    decode_telemetry,
    event_packet,
    split_arguments,
    telemetry_packet,
)
from fprimepy.gds.dictionary import Arg, Dictionary
from fprimepy.gds.packets import EventPacket, TelemetryPacket, decode_packet
from fprimepy.topology import load_topology
from tests.gds.gdskit import REF


def test_split_arguments_keeps_quoted_text_and_columns() -> None:
    tokens = split_arguments('x.CMD 1, "two words"  0x1F', start_col=5)
    assert [(t.text, t.col) for t in tokens] == [
        ("x.CMD", 5),
        ("1", 11),
        ("two words", 14),
        ("0x1F", 27),
    ]
    with pytest.raises(ValueError, match="unterminated"):
        split_arguments('x.CMD "open')


@pytest.mark.parametrize(
    ("annotation", "text", "value"),
    [
        (U32, "0x10", 16),
        (I8, "-128", -128),
        (F32, "2.5", 2.5),
        (bool, "yes", True),
        (bool, "OFF", False),
        (SignalType, "square", SignalType.SQUARE),
        (SignalType, "2", SignalType.TRIANGLE),
        (String[5], "hello", "hello"),
    ],
)
def test_text_converts_to_the_argument_type(annotation: object, text: str, value: object) -> None:
    assert convert_argument(Arg("a", annotation), text) == value


@pytest.mark.parametrize(
    ("annotation", "text", "message"),
    [
        (U8, "256", "a (U8): input should be less than or equal to 255"),
        (U32, "1.5", "a must be an integer (U32), not '1.5'"),
        (F32, "fast", "a must be a number (F32), not 'fast'"),
        (bool, "maybe", "a must be true or false, not 'maybe'"),
        (SignalType, "SAW", "a must be one of SINE, SQUARE, TRIANGLE, not 'SAW'"),
        (String[3], "long", "a (string size 3): string should have at most 3 characters"),
    ],
)
def test_a_value_that_does_not_fit_says_why(annotation: object, text: str, message: str) -> None:
    with pytest.raises(ValueError, match="^" + message.replace("(", r"\(").replace(")", r"\)")):
        convert_argument(Arg("a", annotation), text)


def test_records_survive_the_packet_round_trip() -> None:
    d = Dictionary.from_topology(load_topology(REF))
    event = EventRecord(
        0x1000,
        "signalGen",
        "SettingsChanged",
        Severity.ACTIVITY_HI,
        Time(3, 250_000),
        (2.0, 0.5, SignalType.SQUARE),
        "Set frequency 2.00 Hz, amplitude 0.50, shape SQUARE",
    )
    packet = decode_packet(event_packet(d, event))
    assert isinstance(packet, EventPacket)
    assert decode_event(d, packet) == event
    tlm = TlmRecord(0x1001, "signalGen", "Type", Time(4), SignalType.TRIANGLE)
    triple = decode_packet(telemetry_packet(d, tlm))
    assert isinstance(triple, TelemetryPacket)
    two = TelemetryPacket(triple.body + triple.body)  # F Prime may pack several triples
    assert [r.value for r in decode_telemetry(d, two)] == [SignalType.TRIANGLE] * 2
