"""The member of value 0 of an enum argument is a value like any other, on every path that reads
or writes one: the ground decoder, the console, ``fprimepy cmd``, sequences and the transport
codec. The subject is the generated ResCap mission, whose ``EnvSensor.enemy`` is 0."""

from __future__ import annotations

import enum
from pathlib import Path

import pytest

from fprimepy import EventRecord, Severity, Time
from fprimepy.gds.codec import convert_argument, decode_event, encode_args, event_packet
from fprimepy.gds.console import ConsoleState
from fprimepy.gds.dictionary import Dictionary
from fprimepy.gds.packets import EventPacket, decode_packet
from fprimepy.gds.sequence import parse_sequence
from fprimepy.topology import load_topology
from fprimepy.transport.codec import PortCodec


@pytest.fixture(scope="module")
def dictionary(rescap_deployment: Path) -> Dictionary:
    """The dictionary as a ground client has it: written to JSON and read back."""
    made = Dictionary.from_topology(load_topology(rescap_deployment / "topology.yaml"))
    return Dictionary.from_json(made.to_json())


def _sensor(dictionary: Dictionary) -> type[enum.IntEnum]:
    sensor = dictionary.command("envManager.SET_ENV").args[0].enum
    assert sensor is not None
    assert sensor(0).name == "enemy"
    return sensor


def test_the_zero_member_converts_by_name(dictionary: Dictionary) -> None:
    arg = dictionary.command("envManager.SET_ENV").args[0]
    assert convert_argument(arg, "enemy") == 0
    assert convert_argument(arg, "ENEMY") == 0
    assert convert_argument(arg, "0") == 0
    assert convert_argument(arg, "ground_casualty") == 1


def test_the_console_accepts_the_zero_member_it_completes(dictionary: Dictionary) -> None:
    console = ConsoleState(dictionary)
    parsed = console.parse("envManager.SET_ENV enemy true")
    assert parsed is not None, console.status
    definition, values = parsed
    assert values == [0, True]
    assert encode_args(definition, values) == b"\x00\x00\x00\x00\xff"  # F Prime: true is 0xFF


def test_a_sequence_with_the_zero_member_checks(dictionary: Dictionary) -> None:
    sequence = parse_sequence("R00:00:01 envManager.SET_ENV enemy true\n", dictionary)
    assert [tuple(step.values) for step in sequence.steps] == [(0, True)]


def test_the_ground_decoder_names_an_event_argument_of_value_zero(
    rescap_deployment: Path, dictionary: Dictionary
) -> None:
    event = EventRecord(
        dictionary.events["envManager.ENV_SET"].id,
        "envManager",
        "ENV_SET",
        Severity.ACTIVITY_HI,
        Time(3),
        ("enemy", True),
        "Environment: enemy = True",
    )
    packet = decode_packet(event_packet(dictionary, event))
    assert isinstance(packet, EventPacket)
    decoded = decode_event(dictionary, packet)
    assert (decoded.instance, decoded.name, decoded.text) == (
        "envManager",
        "ENV_SET",
        "Environment: enemy = True",
    )


def test_the_transport_codec_carries_the_zero_member(dictionary: Dictionary) -> None:
    from fprimepy.components.mission.ports import EnvSet

    sensor = _sensor(dictionary)
    codec = PortCodec(EnvSet)
    assert codec.decode_args(codec.encode_args(("enemy", False))) == ("enemy", False)
    assert sensor["enemy"] == 0 and not sensor["enemy"]  # the member the lookups once dropped
