"""Events (ids, time tags, throttling with reset) and telemetry (always / on change)."""

from __future__ import annotations

from fprimepy import Severity
from fprimepy.testing import ComponentHarness
from tests.core.parts import Thermostat


def test_event_has_absolute_id_severity_time_and_formatted_text() -> None:
    h = ComponentHarness(Thermostat, base_id=0x100)
    h.set_time(12.25)
    h.component.Heating(3.0)
    (record,) = h.events["Heating"]
    assert record.id == 0x100 + Thermostat.__fprimepy_model__.events["Heating"].id  # type: ignore[operator]
    assert record.severity is Severity.ACTIVITY_HI
    assert float(record.time) == 12.25
    assert record.text == "Heating for 3.0 s"


def test_throttled_event_stops_after_its_count_until_cleared() -> None:
    h = ComponentHarness(Thermostat)
    for v in range(5):
        h.component.TooCold(float(v))
    assert len(h.events["TooCold"]) == 2
    h.component.throttle_clear("TooCold")
    h.component.TooCold(9.0)
    assert [r.args for r in h.events["TooCold"]] == [(0.0,), (1.0,), (9.0,)]


async def test_throttle_with_every_resets_after_the_interval() -> None:
    h = ComponentHarness(Thermostat)
    h.component.TooHot(1.0)
    h.component.TooHot(2.0)
    await h.advance(4.9)
    h.component.TooHot(3.0)
    await h.advance(0.2)
    h.component.TooHot(4.0)
    assert h.event_args("TooHot") == [(1.0,), (4.0,)]


def test_telemetry_update_always_sends_every_write() -> None:
    h = ComponentHarness(Thermostat)
    for v in (1.0, 1.0, 2.0):
        h.component.Temperature.write(v)
    assert h.tlm("Temperature") == [1.0, 1.0, 2.0]


def test_telemetry_on_change_sends_first_write_then_only_changes() -> None:
    h = ComponentHarness(Thermostat)
    for v in (1, 1, 2, 2, 1):
        h.component.Mode.write(v)
    assert h.tlm("Mode") == [1, 2, 1]
