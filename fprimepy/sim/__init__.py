"""The built-in simulator: a 2-D world on the mission's decomposed map, kinematic robots, scenarios.

::

    from fprimepy.sim import load_scenario, prepare, simulate

    sim = prepare(Path("deployment"), load_scenario("specs/rescap/scenario.yaml"), Path("out"))
    result = simulate(sim)            # virtual clock: faster than real time, in event order

Vehicles (:class:`Quadrotor` with an altitude, :class:`GroundVehicle`) follow routes through the
adjacency graph of free pieces, never entering the regions they avoid. The simulator's components
(Start, Move, the actions, each robot's stepping) are in ``fprimepy.components.sim``. Pictures are drawn by
:mod:`fprimepy.sim.render`; the thesis's missions as demonstrations are in :mod:`fprimepy.demos`.
``fprimepy run`` simulates the robots of a team generated with ``--nodes``, on each robot's node, and
plays its scenario on the ground node (:mod:`fprimepy.sim.live`). A mission without a scenario runs
in an environment generated from it (:mod:`fprimepy.sim.environment`, :func:`generated_environment`).
"""

from fprimepy.sim.environment import GeneratedEnvironment
from fprimepy.sim.routes import allowed_area, locate, route_to
from fprimepy.sim.runner import (
    Robot,
    Simulation,
    SimulationResult,
    generated_environment,
    prepare,
    robots_of,
    simulate,
)
from fprimepy.sim.scenario import RobotSetup, Scenario, Step, load_scenario, parse_scenario
from fprimepy.sim.vehicles import GroundVehicle, Quadrotor, Sample, Vehicle
from fprimepy.sim.world import EnvChange, Mark, Photo, World

__all__ = (
    "EnvChange",
    "GeneratedEnvironment",
    "GroundVehicle",
    "Mark",
    "Photo",
    "Quadrotor",
    "Robot",
    "RobotSetup",
    "Sample",
    "Scenario",
    "Simulation",
    "SimulationResult",
    "Step",
    "Vehicle",
    "World",
    "allowed_area",
    "generated_environment",
    "load_scenario",
    "locate",
    "parse_scenario",
    "prepare",
    "robots_of",
    "route_to",
    "simulate",
)
