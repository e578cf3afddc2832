"""F Prime's time: seconds and microseconds, rounded as a whole."""

from __future__ import annotations

from fprimepy import Time


def test_time_from_float_rounds_the_total_not_the_fraction() -> None:
    assert Time.from_float(8.999999999999984) == Time(9, 0)
    assert Time.from_float(1.25) == Time(1, 250_000)
    assert str(Time.from_float(0.0000015)) == "0.000002"
    assert float(Time(3, 500_000)) == 3.5
