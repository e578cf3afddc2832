"""The text of the files ``fprimepy new`` writes, as :class:`string.Template` strings.

Placeholders are ``$name`` / ``${name}`` (Python code and YAML use braces, never dollars):

* components and their tests: ``${Name}`` (the class), ``${module}`` (the dotted module the test
  imports), ``${all}`` (the module's ``__all__``);
* deployments: ``${topology}`` (its name), ``${package}`` and ``${module}`` (where the component is),
  ``${Name}``, ``${instance}`` and ``${instance_key}`` (the instance's aligned YAML key);
* missions: ``${name}`` (the project), ``${Title}`` (the robot in the scenario).
"""

from __future__ import annotations

from string import Template

__all__ = (
    "COMPONENTS",
    "DEPLOYMENT_PACKAGE",
    "DEPLOYMENT_TOPOLOGY",
    "MISSION_MAP",
    "MISSION_PROJECT",
    "MISSION_SCENARIO",
    "TESTS",
)

# ------------------------------------------------------------------------------------ components

_ACTIVE = '''\
"""${Name}: an active component (made by ``fprimepy new component``).

Every tick of a rate group on ``schedIn`` is queued, then handled on the
component's own task: it adds the parameter ``STEP`` to a count and writes the
count to the channel ``Count``. The command ``${Name}_Set`` sets the count and
reports it with the event ``CountSet``.
"""

from __future__ import annotations

from typing import Any

from fprimepy import (
    U32,
    ActiveComponent,
    Sched,
    Severity,
    async_input,
    command,
    event,
    parameter,
    telemetry,
)

__all__ = ${all}


class ${Name}(ActiveComponent):
    """Counts the ticks of a rate group, ``STEP`` at a time."""

    STEP = parameter(U32, default=1, id=0, description="added on every tick")

    Count = telemetry(U32, id=0)

    def __init__(self, name: str, **kwargs: Any) -> None:
        super().__init__(name, **kwargs)
        self.count = 0

    @async_input(Sched, queue_full="drop")
    def schedIn(self, index: int, context: int) -> None:
        """A tick of a rate group (queued; dropped if the queue is full)."""
        self.count += self.STEP.value
        self.Count.write(self.count)

    @command(kind="async")
    def ${Name}_Set(self, value: U32) -> None:
        """Set the count."""
        self.count = value
        self.Count.write(value)
        self.CountSet(value)

    @event(Severity.ACTIVITY_HI, "Count set to {}", id=0)
    def CountSet(self, count: U32) -> None: ...
'''

_QUEUED = '''\
"""${Name}: a queued component (made by ``fprimepy new component``).

Amounts arriving on ``amountIn`` and commands wait in the component's queue;
every tick of a rate group on ``schedIn`` handles what is queued, on the rate
group's task. Each amount, times the parameter ``STEP``, is added to a count
written to the channel ``Count``. The command ``${Name}_Set`` sets the count and
reports it with the event ``CountSet``.
"""

from __future__ import annotations

from typing import Any

from fprimepy import (
    U32,
    Port,
    QueuedComponent,
    Sched,
    Severity,
    async_input,
    command,
    event,
    parameter,
    sync_input,
    telemetry,
)

__all__ = ${all}


class Amount(Port):
    """An amount to add to the count."""

    amount: U32


class ${Name}(QueuedComponent):
    """Adds up the amounts it receives, ``STEP`` times each, at every tick."""

    STEP = parameter(U32, default=1, id=0, description="multiplies every amount")

    Count = telemetry(U32, id=0)

    def __init__(self, name: str, **kwargs: Any) -> None:
        super().__init__(name, **kwargs)
        self.count = 0

    @async_input(Amount, queue_full="drop")
    def amountIn(self, index: int, amount: int) -> None:
        """An amount to add (at the next tick; dropped if the queue is full)."""
        self.count += amount * self.STEP.value
        self.Count.write(self.count)

    @sync_input(Sched)
    def schedIn(self, index: int, context: int) -> None:
        """A tick of a rate group: handle the queued amounts and commands."""
        self.dispatch_current_messages()

    @command(kind="async")
    def ${Name}_Set(self, value: U32) -> None:
        """Set the count (at the next tick)."""
        self.count = value
        self.Count.write(value)
        self.CountSet(value)

    @event(Severity.ACTIVITY_HI, "Count set to {}", id=0)
    def CountSet(self, count: U32) -> None: ...
'''

_PASSIVE = '''\
"""${Name}: a passive component (made by ``fprimepy new component``).

Every tick of a rate group on ``schedIn`` is handled at once, on the rate
group's task: it adds the parameter ``STEP`` to a count and writes the count to
the channel ``Count``. The command ``${Name}_Set`` sets the count and reports it
with the event ``CountSet``.
"""

from __future__ import annotations

from typing import Any

from fprimepy import (
    U32,
    PassiveComponent,
    Sched,
    Severity,
    command,
    event,
    parameter,
    sync_input,
    telemetry,
)

__all__ = ${all}


class ${Name}(PassiveComponent):
    """Counts the ticks of a rate group, ``STEP`` at a time."""

    STEP = parameter(U32, default=1, id=0, description="added on every tick")

    Count = telemetry(U32, id=0)

    def __init__(self, name: str, **kwargs: Any) -> None:
        super().__init__(name, **kwargs)
        self.count = 0

    @sync_input(Sched)
    def schedIn(self, index: int, context: int) -> None:
        """A tick of a rate group."""
        self.count += self.STEP.value
        self.Count.write(self.count)

    @command()  # passive: a sync (or guarded) command, handled as it arrives
    def ${Name}_Set(self, value: U32) -> None:
        """Set the count."""
        self.count = value
        self.Count.write(value)
        self.CountSet(value)

    @event(Severity.ACTIVITY_HI, "Count set to {}", id=0)
    def CountSet(self, count: U32) -> None: ...
'''

#: kind -> the component module
COMPONENTS: dict[str, Template] = {
    "active": Template(_ACTIVE),
    "queued": Template(_QUEUED),
    "passive": Template(_PASSIVE),
}

# ----------------------------------------------------------------------------------------- tests

_TEST_HEADER = '''\
"""Unit tests of ${Name} (made by ``fprimepy new component``).

fprimepy's one-component harness connects every output port to a recorder
(command responses, events, telemetry, parameter saves), answers the parameter
database's requests itself and keeps time virtual.
"""

from __future__ import annotations

from fprimepy import CmdResponse
from fprimepy.testing import ComponentHarness

# isort: split
# the component under test: an import block of its own, however ruff or isort
# classifies its module (first party or not) in your project's layout
from ${module} import ${Name}
'''

_TEST_ACTIVE = (
    _TEST_HEADER
    + """

def test_set_answers_ok_reports_the_count_and_writes_it() -> None:
    h = ComponentHarness(${Name})
    h.send_cmd("${Name}_Set", 5)
    assert h.cmd_responses == []  # an async command waits in the queue
    assert h.dispatch_all() == 1  # pump the queue, as the component's task would
    h.assert_cmd_response(0, "${Name}_Set", CmdResponse.OK)
    assert h.event_args("CountSet") == [(5,)]
    assert h.tlm("Count") == [5]


def test_every_tick_adds_the_step_parameter() -> None:
    h = ComponentHarness(${Name})
    h.send_cmd("STEP_PRM_SET", 3)  # parameter commands are handled at once
    h.assert_cmd_response(0, "STEP_PRM_SET", CmdResponse.OK)
    h.invoke("schedIn", 0, 0)
    h.invoke("schedIn", 0, 0)
    assert h.dispatch_all() == 2
    assert h.tlm("Count") == [3, 6]


def test_the_step_is_loaded_from_the_parameter_database() -> None:
    h = ComponentHarness(${Name})
    h.param_set("STEP", 10)  # what the parameter database answers
    h.load_parameters()  # as at start
    h.invoke("schedIn", 0, 0)
    h.dispatch_all()
    assert h.tlm("Count") == [10]
"""
)

_TEST_QUEUED = (
    _TEST_HEADER
    + """

def test_set_answers_ok_at_the_next_tick_reports_the_count_and_writes_it() -> None:
    h = ComponentHarness(${Name})
    h.send_cmd("${Name}_Set", 5)
    assert h.cmd_responses == []  # an async command waits in the queue
    h.invoke("schedIn", 0, 0)  # the rate group's tick handles the queue
    h.assert_cmd_response(0, "${Name}_Set", CmdResponse.OK)
    assert h.event_args("CountSet") == [(5,)]
    assert h.tlm("Count") == [5]


def test_amounts_are_added_step_times_each_at_the_next_tick() -> None:
    h = ComponentHarness(${Name})
    h.send_cmd("STEP_PRM_SET", 3)  # parameter commands are handled at once
    h.assert_cmd_response(0, "STEP_PRM_SET", CmdResponse.OK)
    h.invoke("amountIn", 0, 1)
    h.invoke("amountIn", 0, 2)
    assert h.tlm("Count") == []  # queued
    assert h.queue_depth == 2
    h.invoke("schedIn", 0, 0)
    assert h.tlm("Count") == [3, 9]


def test_the_step_is_loaded_from_the_parameter_database() -> None:
    h = ComponentHarness(${Name})
    h.param_set("STEP", 10)  # what the parameter database answers
    h.load_parameters()  # as at start
    h.invoke("amountIn", 0, 2)
    h.dispatch_all()  # or pump the queue directly
    assert h.tlm("Count") == [20]
"""
)

_TEST_PASSIVE = (
    _TEST_HEADER
    + """

def test_set_answers_ok_reports_the_count_and_writes_it() -> None:
    h = ComponentHarness(${Name})
    h.send_cmd("${Name}_Set", 5)  # a sync command is handled at once
    h.assert_cmd_response(0, "${Name}_Set", CmdResponse.OK)
    assert h.event_args("CountSet") == [(5,)]
    assert h.tlm("Count") == [5]


def test_every_tick_adds_the_step_parameter() -> None:
    h = ComponentHarness(${Name})
    h.send_cmd("STEP_PRM_SET", 3)
    h.assert_cmd_response(0, "STEP_PRM_SET", CmdResponse.OK)
    h.invoke("schedIn", 0, 0)
    h.invoke("schedIn", 0, 0)
    assert h.tlm("Count") == [3, 6]


def test_the_step_is_loaded_from_the_parameter_database() -> None:
    h = ComponentHarness(${Name})
    h.param_set("STEP", 10)  # what the parameter database answers
    h.load_parameters()  # as at start
    h.invoke("schedIn", 0, 0)
    assert h.tlm("Count") == [10]
"""
)

#: kind -> the component's test module
TESTS: dict[str, Template] = {
    "active": Template(_TEST_ACTIVE),
    "queued": Template(_TEST_QUEUED),
    "passive": Template(_TEST_PASSIVE),
}

# ------------------------------------------------------------------------------------ deployment

DEPLOYMENT_TOPOLOGY = Template("""\
# ${topology} (made by `fprimepy new deployment`): the standard services and one component,
# ${instance}, whose class is in the package ${package}/ beside this file.
#   fprimepy check topology.yaml                  # validate, print instances and connections
#   fprimepy run topology.yaml --duration 3       # run; Ctrl-C or SIGTERM stops cleanly
topology: ${topology}
instances:
  cmdDisp:     {class: fprimepy.components.svc.CommandDispatcher, base_id: 0x0100, queue_size: 64}
  eventLogger: {class: fprimepy.components.svc.EventLogger, base_id: 0x0200, queue_size: 256}
  tlmStore:    {class: fprimepy.components.svc.TelemetryStore, base_id: 0x0300}
  # add `init: {path: params.dat}` to keep parameters saved with PRM_SAVE_FILE across runs
  prmDb:       {class: fprimepy.components.svc.PrmDb, base_id: 0x0400, queue_size: 32}
  timeSource:  {class: fprimepy.components.svc.TimeSource, base_id: 0x0500}
  rateDriver:  {class: fprimepy.components.svc.RateGroupDriver, base_id: 0x0600, init: {period: 0.5, dividers: [1]}}
  rateGroup1:  {class: fprimepy.components.svc.RateGroup, base_id: 0x0700}
  ${instance_key}{class: ${module}.${Name}, base_id: 0x1000, queue_size: 16}
connections:
  - rateDriver.cycleOut[0] -> rateGroup1.CycleIn          # 2 Hz
  - rateGroup1.RateGroupMemberOut[0] -> ${instance}.schedIn
  - rateGroup1.RateGroupMemberOut[1] -> tlmStore.Run
patterns: {command: cmdDisp, event: eventLogger, telemetry: tlmStore, param: prmDb, time: timeSource}
""")

DEPLOYMENT_PACKAGE = Template('''\
"""The ${topology} deployment's components (made by ``fprimepy new deployment``)."""
''')

# --------------------------------------------------------------------------------------- mission

MISSION_PROJECT = Template("""\
# ${Title}: a robot patrols the four rooms of map.yaml; when it senses a person it stays where it
# is and greets them (made by `fprimepy new mission`).
#   fprimepy spec check ${name}.yaml      # parse and lower the specification
#   fprimepy synth ${name}.yaml           # find a strategy
#   fprimepy demo ${name}.yaml            # synthesize, generate, simulate scenario.yaml
name: ${name}
description: ${Title} patrols four rooms and greets the people it meets
sensors: [person]
actions:
  - greet: sync                   # or async_interruptible, async_uninterruptible
map: map.yaml
options:
  parser: structured
  semantics: robotics
specification: |
  Env starts with false
  Robot starts in base with false
  # the reaction: greet exactly while a person is there, and stay meanwhile
  Do greet if and only if you are sensing person
  If you are sensing person then stay there
  # the patrol
  Group rooms is base, hall, lab, yard
  If you are not sensing person then visit all rooms
""")

MISSION_MAP = Template("""\
# The rooms of the ${name} mission: four squares of 100 m, around a corner. Metric, y up.
description: ${Title}'s four rooms
units: m
boundary: [[0, 0], [200, 0], [200, 200], [0, 200]]
regions:
  - name: base
    points: [[0, 0], [100, 0], [100, 100], [0, 100]]
    color: "#4c72b0"
  - name: hall
    points: [[100, 0], [200, 0], [200, 100], [100, 100]]
    color: "#55a868"
  - name: lab
    points: [[100, 100], [200, 100], [200, 200], [100, 200]]
    color: "#dd8452"
  - name: yard
    points: [[0, 100], [100, 100], [100, 200], [0, 200]]
    color: "#8172b3"
""")

MISSION_SCENARIO = Template("""\
# The ${name} mission in the built-in simulator: `fprimepy demo ${name}.yaml`. The robot patrols;
# a person appears at 15 s: it stays and greets them until they leave at 25 s, then patrols on.
duration: 40
robots:
  ${Title}:
    vehicle: ground               # or quadrotor
    speed: 20                     # m/s: about 5 s from room to room
    actions:
      greet: mark                 # marked on the map where it happened
timeline:
  - {at: 15, set: {person: true}}
  - {at: 25, set: {person: false}}
""")
