"""Shared pieces of the ground-system tests: the reference topology and deployments on it."""

from __future__ import annotations

import contextlib
import os
import signal
import socket
import subprocess
from pathlib import Path
from typing import Any

from fprimepy import Clock, VirtualClock
from fprimepy.topology import Deployment, load_topology

ROOT = Path(__file__).resolve().parents[2]
REF = ROOT / "topologies" / "ref.yaml"

SEQUENCER_TOPOLOGY = """\
topology: SeqRef
instances:
  cmdDisp:     {class: fprimepy.components.svc.CommandDispatcher, base_id: 0x0100, queue_size: 64}
  eventLogger: {class: fprimepy.components.svc.EventLogger,       base_id: 0x0200, queue_size: 256}
  tlmStore:    {class: fprimepy.components.svc.TelemetryStore,    base_id: 0x0300}
  prmDb:       {class: fprimepy.components.svc.PrmDb,             base_id: 0x0400}
  timeSource:  {class: fprimepy.components.svc.TimeSource,        base_id: 0x0500}
  cmdSeq:      {class: fprimepy.components.svc.CmdSequencer,      base_id: 0x0600}
  counter:     {class: fprimepy.components.demo.Counter,          base_id: 0x1200}
connections:
  - cmdSeq.comCmdOut -> cmdDisp.seqCmdBuff[0]
  - cmdDisp.seqCmdStatus[0] -> cmdSeq.cmdResponseIn
patterns:
  command: cmdDisp
  event: eventLogger
  telemetry: tlmStore
  param: prmDb
  time: timeSource
"""


def ref_deployment(tmp_path: Path, clock: Clock | None = None, **extra: Any) -> Deployment:
    overrides = {"prmDb": {"path": str(tmp_path / "params.dat")}, **extra}
    return Deployment(load_topology(REF), clock=clock or VirtualClock(), overrides=overrides)


def sequencer_topology(tmp_path: Path) -> Path:
    path = tmp_path / "seqref.yaml"
    path.write_text(SEQUENCER_TOPOLOGY)
    return path


def free_port() -> int:
    """A free TCP port on 127.0.0.1 (for a server a test starts)."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port: int = s.getsockname()[1]
        return port


def stop_process_group(proc: subprocess.Popen[bytes]) -> None:
    """Stop a process a test started with ``start_new_session=True``, and its whole group."""
    if proc.poll() is None:
        os.killpg(proc.pid, signal.SIGTERM)
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait(timeout=5)
    # fprime-gds's comm and plugin processes share the group and may outlive its parent
    with contextlib.suppress(ProcessLookupError):
        os.killpg(proc.pid, signal.SIGKILL)
