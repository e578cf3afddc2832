"""Two nodes in one process, each with its own Zenoh session on loopback."""

from __future__ import annotations

import asyncio
import time
from collections.abc import AsyncIterator, Callable
from contextlib import AbstractAsyncContextManager, asynccontextmanager
from pathlib import Path
from typing import Any

import pytest

from fprimepy.components.demo import Counter
from fprimepy.components.svc import CommandDispatcher, EventLogger, PrmDb
from fprimepy.core.fw import CmdResponse, ParamValid
from fprimepy.core.types import U32, serialize
from fprimepy.topology import Deployment, load_topology
from fprimepy.transport import (
    NodeConfig,
    NodeLink,
    PeerUnavailableError,
    RemoteCallError,
    plan_node,
)
from tests.transport.conftest import event_texts, until
from tests.transport.parts import Server


async def test_sync_call_returns_the_remote_handlers_result(node: Any) -> None:
    async with node("b"), node("a") as (a, link):
        assert await link.wait_for_peers(5.0)
        assert a["client"].addOut(2, 3) == 5


async def test_remote_handler_exception_is_a_clear_error_not_an_empty_reply(node: Any) -> None:
    async with node("b"), node("a") as (a, link):
        assert await link.wait_for_peers(5.0)
        with pytest.raises(
            RemoteCallError,
            match=r"server\.addIn\[0\] on node b: ZeroDivisionError: b must not be 0",
        ):
            a["client"].addOut(1, 0)


async def test_sync_call_back_into_the_calling_node_does_not_deadlock(node: Any) -> None:
    async with node("b") as (_, b_link), node("a") as (a, link):
        assert await link.wait_for_peers(5.0)
        assert await b_link.wait_for_peers(5.0)  # b calls back into a
        assert a["client"].addOut(-4, 10) == 15  # server asks helper (node a) for 4 + 1
        assert a["helper"].echoed == [4]


async def test_sync_call_to_an_absent_peer_fails_at_once_with_the_port_and_node(
    node: Any,
) -> None:
    async with node("a", reply_within=1.0) as (a, _):
        start = time.monotonic()
        with pytest.raises(
            PeerUnavailableError, match=r"server\.addIn\[0\] is on node b, which is not reachable"
        ):
            a["client"].addOut(1, 2)
        assert time.monotonic() - start < 1.0


async def test_async_messages_arrive_in_order(node: Any) -> None:
    async with node("b") as (b, _), node("a") as (a, link):
        assert await link.wait_for_peers(5.0)
        for i in range(3):
            a["client"].countOut[0](i)
        await until(lambda: b["server"].counts == [0, 1, 2])


async def test_a_bad_call_of_a_remote_async_port_raises_in_the_caller_and_sends_nothing(
    node: Any,
) -> None:
    async with node("b") as (b, _), node("a") as (a, link):
        assert await link.wait_for_peers(5.0)
        count = a["client"].countOut[0]
        with pytest.raises(TypeError, match=r"client\.countOut\[0\]\(\) takes 1 positional"):
            count(1, 2)
        with pytest.raises(ValueError, match="port Count: "):
            count(-1)
        count(5)
        await until(lambda: b["server"].counts == [5])


async def test_queue_full_on_arrival_applies_the_receiving_ports_drop_policy(node: Any) -> None:
    async with node("b") as (b, _), node("a") as (a, link):
        assert await link.wait_for_peers(5.0)
        for i in range(200):
            a["client"].countOut[0](i)
        server = b["server"]
        assert isinstance(server, Server)

        def settled() -> bool:
            stats = server.statistics()
            assert stats is not None
            return stats.depth == 0 and len(server.counts) + stats.dropped == 200

        await until(settled)
        stats = server.statistics()
        assert stats is not None and stats.dropped > 0
        assert server.counts == sorted(server.counts)


async def test_queue_full_on_arrival_of_an_assert_port_is_counted_and_reported(
    node: Any,
) -> None:
    async with node("b") as (b, b_link), node("a") as (a, link):
        assert await link.wait_for_peers(5.0)
        for i in range(50):
            a["client"].countOut[1](i)
        await until(lambda: len(b["server"].strict) + b_link.rejected == 50)
        assert b_link.rejected > 0
        [text, *_] = event_texts(b, "QUEUE_FULL_ON_ARRIVAL")
        assert text.startswith("[b] a message on client.countOut[1] met a full queue on arrival")


async def test_messages_sent_while_the_peer_is_away_are_delivered_when_it_returns(
    node: Any,
) -> None:
    async with node("a") as (a, link):
        for i in range(3):
            a["client"].countOut[0](i)
        assert link.statistics().held == 3
        async with node("b") as (b, _):
            await until(lambda: b["server"].counts == [0, 1, 2])
            assert "[b] node a is present" in event_texts(b, "PEER_UP")
        assert "[a] node b is present" in event_texts(a, "PEER_UP")
        assert event_texts(a, "MESSAGES_DELIVERED") == [
            "[a] 3 message(s) on client.countOut[0] held while node b was away, delivered"
        ]


async def test_drop_policy_counts_messages_sent_while_the_peer_is_away(node: Any) -> None:
    async with node("a", offline={"client.countOut[0]": "drop"}) as (a, link):
        for i in range(3):
            a["client"].countOut[0](i)
        assert link.statistics().dropped == 3
        async with node("b") as (b, _):
            await until(lambda: bool(event_texts(a, "MESSAGES_DROPPED")))
            a["client"].countOut[0](7)
            await until(lambda: b["server"].counts == [7])
        assert event_texts(a, "MESSAGES_DROPPED") == [
            "[a] 3 message(s) on client.countOut[0] were dropped while node b was away"
        ]


async def test_a_peer_that_leaves_and_returns_produces_events_on_both_sides(node: Any) -> None:
    async with node("a") as (a, link):
        async with node("b") as (b, _):
            assert await link.wait_for_peers(5.0)
        await until(lambda: "[a] node b went away" in event_texts(a, "PEER_LOST"))
        with pytest.raises(PeerUnavailableError):
            a["client"].addOut(1, 2)
        async with node("b") as (b, _):
            assert await link.wait_for_peers(5.0)
            assert a["client"].addOut(1, 2) == 3
            await until(lambda: "[b] node a is present" in event_texts(b, "PEER_UP"))
        assert event_texts(a, "PEER_UP") == ["[a] node b is present"] * 2


async def test_a_client_node_reaches_its_peer_through_a_router_node(node: Any) -> None:
    async with node("b", mode="router") as (b, _), node("a", mode="client") as (a, link):
        assert await link.wait_for_peers(5.0)
        assert a["client"].addOut(20, 22) == 42
        a["client"].countOut[0](9)
        await until(lambda: b["server"].counts == [9])


COMMANDS = """\
topology: Commands
instances:
  cmdDisp:     {class: fprimepy.components.svc.CommandDispatcher, base_id: 0x100, node: a}
  eventLogger: {class: fprimepy.components.svc.EventLogger, base_id: 0x200, node: a}
  tlmStore:    {class: fprimepy.components.svc.TelemetryStore, base_id: 0x300, node: a}
  timeSource:  {class: fprimepy.components.svc.TimeSource, base_id: 0x400, node: a}
  prmDb:       {class: fprimepy.components.svc.PrmDb, base_id: 0x500, node: a}
  simManager:  {class: fprimepy.components.mission.SimManager, base_id: 0x1000, node: b}
  counter:     {class: fprimepy.components.demo.Counter, base_id: 0x2000, node: b}
patterns: {command: cmdDisp, event: eventLogger, telemetry: tlmStore, time: timeSource, param: prmDb}
"""


Runner = Callable[..., AbstractAsyncContextManager[tuple[Deployment, NodeLink]]]


@pytest.fixture
def services(tmp_path: Path, ports: dict[str, str]) -> Runner:
    """Node a: the services; node b: components that command, log and read parameters."""
    path = tmp_path / "commands.yaml"
    path.write_text(COMMANDS, encoding="utf-8")
    topology = load_topology(path)

    @asynccontextmanager
    async def run(name: str, *, wait: bool = True) -> AsyncIterator[tuple[Deployment, NodeLink]]:
        plan = plan_node(topology, name)
        others = tuple(e for n, e in ports.items() if n != name)
        config = NodeConfig(name, listen=(ports[name],), connect=others, wait=5.0)
        link = NodeLink(topology, plan, config)
        dep = Deployment(topology, instances=plan.instances, connector=link.attach)
        async with link:
            assert not wait or await link.wait_for_peers()
            async with dep.running():
                yield dep, link

    return run


async def test_commands_cross_nodes_and_register_again_with_a_restarted_dispatcher(
    services: Runner,
) -> None:
    run = services
    start = 0x1000  # simManager.START, registered from node b
    async with run("b", wait=False):
        async with run("a") as (a, _):
            dispatcher = a["cmdDisp"]
            assert isinstance(dispatcher, CommandDispatcher)
            await until(lambda: start in dispatcher.table)
            assert await asyncio.wait_for(a.command(start), 5.0) == CmdResponse.OK
        async with run("a") as (a, _):  # a new dispatcher: b registers its commands again
            new_dispatcher = a["cmdDisp"]
            assert isinstance(new_dispatcher, CommandDispatcher)
            await until(lambda: start in new_dispatcher.table)
            assert await asyncio.wait_for(a.command(start), 5.0) == CmdResponse.OK


async def test_parameters_come_from_the_remote_database_or_default_while_it_is_away(
    services: Runner,
) -> None:
    async with services("b", wait=False) as (b, _):
        counter = b["counter"]
        assert isinstance(counter, Counter)
        assert counter.STEP.value == 1
        assert counter.STEP.valid == ParamValid.DEFAULT
        [text] = event_texts(b, "PARAM_DEFAULTS")
        assert text.startswith("[b] counter.prmGetOut[0] read no parameter, the defaults are used")
    async with services("a", wait=False) as (a, _):
        prm_db = a["prmDb"]
        assert isinstance(prm_db, PrmDb)
        prm_db.table[0x2000] = serialize(U32, 5)
        async with services("b") as (b, _):
            counter = b["counter"]
            assert isinstance(counter, Counter)
            assert (counter.STEP.value, counter.STEP.valid) == (5, ParamValid.VALID)
            assert event_texts(b, "PARAM_DEFAULTS") == []


async def test_a_node_stamps_its_events_on_the_time_nodes_clock_before_and_after_they_meet(
    services: Runner,
) -> None:
    async with services("b", wait=False) as (b, link):
        [alone] = [r for r in b.unlogged if r.name == "PARAM_DEFAULTS"]
        # before node a (the time source) is there: workstation time, not seconds since b started
        assert abs(float(alone.time) - time.time()) < 5.0
        assert link.time_node == "a"
        assert link.clock_note() == (
            "times: UTC on node a's clock (its time source): this node stamps its events with "
            "its own clock plus the offset measured from a"
        )
        async with services("a", wait=False) as (a, ground):
            assert await link.wait_for_peers(5.0) and await link.wait_for_time(5.0)
            on_a = a["timeSource"].input_callable("timeGetPort")()
            assert abs(float(b["counter"].time()) - float(on_a)) < 0.5
            assert ground.clock_note() == (
                "times: UTC on node a's clock (its time source); every node stamps its events "
                "on this clock"
            )


async def test_a_command_to_an_absent_node_answers_execution_error_at_once(
    services: Runner,
) -> None:
    start = 0x1000  # simManager.START, on node b
    async with run_a_without_b(services) as a:
        dispatcher = a["cmdDisp"]
        assert isinstance(dispatcher, CommandDispatcher)
        began = time.monotonic()
        assert await asyncio.wait_for(a.command(start), 5.0) == CmdResponse.EXECUTION_ERROR
        assert time.monotonic() - began < 2.0  # at once, not after a timeout
        assert dispatcher.pending_commands == 0
        logger = a["eventLogger"]
        assert isinstance(logger, EventLogger)
        texts = {r.name: r.text for r in logger.history}
        assert texts["OpCodeError"] == "Opcode 1000 completed with error EXECUTION_ERROR"
        fault = texts["HandlerFault"]
        assert "PeerUnavailableError" in fault and "simManager" in fault


@asynccontextmanager
async def run_a_without_b(services: Runner) -> AsyncIterator[Deployment]:
    """Node a, once node b has registered its commands there and left."""
    start = 0x1000
    async with services("a", wait=False) as (a, link):
        dispatcher = a["cmdDisp"]
        assert isinstance(dispatcher, CommandDispatcher)
        async with services("b"):
            await until(lambda: start in dispatcher.table)
        await until(lambda: not link.present.get("b", False))
        yield a
