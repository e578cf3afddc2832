"""The declared, versioned wire encoding of port arguments."""

from __future__ import annotations

import dataclasses

import pytest

from fprimepy.components.mission.ports import Act, EnvSet, Move, Signal
from fprimepy.core.fw import (
    Cmd,
    CmdResponse,
    CmdResponsePort,
    EventRecord,
    Log,
    ParamValid,
    PrmGet,
    Severity,
    Time,
    TimeGet,
    Tlm,
    TlmRecord,
)
from fprimepy.core.types import String as FwString
from fprimepy.core.types import serialize
from fprimepy.transport import WIRE_VERSION, PortCodec, WireError
from fprimepy.transport.codec import (
    decode_any,
    decode_batch,
    decode_batch_header,
    decode_reply,
    encode_any,
    encode_batch,
    encode_framed_batch,
    encode_reply_error,
    encode_reply_ok,
)
from tests.transport.parts import Add, Count


@pytest.mark.parametrize(
    ("port", "args"),
    [
        (Signal, ("find_casualty", True, "p12")),
        (EnvSet, ("ground_casualty", False)),
        (Move, (1, "p3")),
        (Cmd, (0x1100, 7, ["ground_casualty", True])),
        (Cmd, (0x1100, 8, b"\x00\x01raw")),
        (CmdResponsePort, (0x1100, 7, CmdResponse.VALIDATION_ERROR)),
        (PrmGet, (0x10000,)),
    ],
)
def test_port_arguments_round_trip(port: type, args: tuple[object, ...]) -> None:
    codec = PortCodec(port)
    assert codec.decode_args(codec.encode_args(args)) == args


def test_typed_arguments_use_f_primes_big_endian_serialization() -> None:
    data = PortCodec(Signal).encode_args(("a", True, "p1"))
    assert data == serialize(FwString[40], "a") + b"\x01" + serialize(FwString[40], "p1")
    assert PortCodec(Act).encode_args((3,)) == b"\x03"


def test_an_enum_argument_comes_back_as_its_enum() -> None:
    codec = PortCodec(CmdResponsePort)
    _, _, response = codec.decode_args(codec.encode_args((1, 2, CmdResponse.BUSY)))
    assert response is CmdResponse.BUSY


def test_event_and_telemetry_records_round_trip() -> None:
    event = EventRecord(
        0x10105,
        "resCapExecutor",
        "ENV_UPDATE",
        Severity.ACTIVITY_HI,
        Time(25, 500, 2, 0),
        ("enemy", 1, CmdResponse.OK),
        ">> [ResCap] Environment Sensor Updates: enemy = 1",
    )
    [back] = PortCodec(Log).decode_args(PortCodec(Log).encode_args((event,)))
    assert back == dataclasses.replace(event, args=("enemy", 1, 0))  # enums travel as numbers
    tlm = TlmRecord(0x300, "tlmStore", "Count", Time(1, 2), [1.5, {"x": None}])
    [tlm_back] = PortCodec(Tlm).decode_args(PortCodec(Tlm).encode_args((tlm,)))
    assert (tlm_back, tlm_back.value) == (tlm, [1.5, {"x": None}])


def test_results_round_trip_by_the_ports_return_type() -> None:
    assert PortCodec(Act).decode_result(PortCodec(Act).encode_result(True)) is True
    assert PortCodec(TimeGet).decode_result(PortCodec(TimeGet).encode_result(Time(3, 4))) == Time(
        3, 4
    )
    prm = PortCodec(PrmGet)
    assert prm.decode_result(prm.encode_result((ParamValid.VALID, b"\x00\x01"))) == (1, b"\x00\x01")


def test_messages_carry_the_version_and_other_versions_are_rejected() -> None:
    message = encode_batch(42, 7, [b"body", b"", b"more"])
    assert message[0] == WIRE_VERSION
    decoded = decode_batch(message)
    assert (decoded.epoch, decoded.first_seq, decoded.bodies) == (42, 7, [b"body", b"", b"more"])
    with pytest.raises(WireError, match="wire version 9 is not supported"):
        decode_batch(bytes([9]) + message[1:])
    with pytest.raises(WireError, match="runs past the end of the batch"):
        decode_batch(message[:-1])


def test_replies_are_ok_with_a_result_or_an_error_with_its_text() -> None:
    assert decode_reply(encode_reply_ok(b"\x01")) == (True, b"\x01")
    assert decode_reply(encode_reply_error("KeyError: 'x'")) == (False, "KeyError: 'x'")


def test_truncated_or_padded_messages_are_wire_errors() -> None:
    codec = PortCodec(Signal)
    data = codec.encode_args(("find_casualty", True, "p12"))
    with pytest.raises(WireError):
        codec.decode_args(data[:-2])
    with pytest.raises(WireError, match="1 unexpected byte"):
        codec.decode_args(data + b"\x00")
    with pytest.raises(WireError, match="unknown value tag 200"):
        decode_any(bytes([200]))


def test_a_value_that_cannot_cross_nodes_is_named() -> None:
    with pytest.raises(TypeError, match=r"object value .* cannot be sent to another node"):
        encode_any(object())
    with pytest.raises(TypeError, match="port Signal takes 3 argument"):
        PortCodec(Signal).encode_args(("a",))


def test_a_batch_of_plain_number_messages_has_no_lengths_between_them() -> None:
    codec = PortCodec(Add)  # two I32 arguments
    assert codec.fixed_size
    framed = [codec.encode_framed((1, -2)), codec.encode_framed((3, 4))]
    assert framed[0] == b"\x00\x00\x00\x01\xff\xff\xff\xfe"  # the arguments, nothing else
    assert codec.framed_packer is not None and codec.framed_packer(1, -2) == framed[0]
    batch = encode_framed_batch(5, 9, framed)
    assert len(batch) == 17 + 16  # header (version, epoch, sequence) and two 8-byte messages
    assert decode_batch_header(batch) == (5, 9)
    assert codec.decode_batch_args(batch) == [(1, -2), (3, 4)]


def test_a_batch_that_is_not_whole_messages_is_a_wire_error_naming_the_port() -> None:
    batch = encode_framed_batch(1, 1, [PortCodec(Count).encode_framed((7,))])
    with pytest.raises(WireError, match="5 bytes is not a whole number of 4-byte Count messages"):
        PortCodec(Count).decode_batch_args(batch + b"\x00")


def test_other_ports_frame_each_message_with_its_length() -> None:
    codec = PortCodec(Signal)
    assert not codec.fixed_size and codec.framed_packer is None
    body = codec.encode_args(("a", True, "p1"))
    batch = encode_framed_batch(2, 3, [codec.encode_framed(("a", True, "p1"))])
    assert batch == encode_batch(2, 3, [body])
    assert codec.iter_batch_args(batch) is None
    assert decode_batch(batch).bodies == [body]


def test_a_plain_number_out_of_its_range_is_named_with_the_port() -> None:
    with pytest.raises(ValueError, match=r"port Count: .*format requires"):
        PortCodec(Count).encode_framed((2**32,))
