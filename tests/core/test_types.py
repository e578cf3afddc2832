"""F Prime's wire format of the serializable types, byte for byte."""

from __future__ import annotations

import pytest

from fprimepy import I32, U16, String
from fprimepy.core.types import deserialize, serialize


@pytest.mark.parametrize(("value", "wire"), [(True, b"\xff"), (False, b"\x00")])
def test_bool_is_one_byte_0xff_or_0x00_as_in_f_prime(value: bool, wire: bytes) -> None:
    assert serialize(bool, value) == wire
    assert deserialize(bool, wire) == (value, 1)


def test_a_bool_byte_other_than_0xff_or_0x00_is_refused_as_f_prime_does() -> None:
    with pytest.raises(ValueError, match=r"0x01, neither 0xff \(true\) nor 0x00"):
        deserialize(bool, b"\x01")


def test_numbers_are_big_endian_and_strings_carry_a_u16_length() -> None:
    assert serialize(U16, 0x1234) == b"\x12\x34"
    assert serialize(I32, -2) == b"\xff\xff\xff\xfe"
    assert serialize(String[8], "abc") == b"\x00\x03abc"
    assert deserialize(String[8], b"\x00\x03abcXYZ") == ("abc", 5)
