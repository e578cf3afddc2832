"""Running ``fprimepy run --node`` processes for the tests (and the benchmark): every socket on
127.0.0.1, every wait bounded, every process killed in the end."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path

import yaml


def speed_up(topology: Path) -> None:
    """Make the stand-in actions quick, so a mission runs in a few seconds of real time."""
    data = yaml.safe_load(topology.read_text(encoding="utf-8"))
    for entry in data["instances"].values():
        init = entry.setdefault("init", {})
        if entry["class"].endswith("StartAction"):
            init["duration"] = 0.3
        elif entry["class"].endswith("MoveAction"):
            init["travel_time"] = 0.4
        elif "duration" in init:
            init["duration"] = 0.2
    topology.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")


class NodeProcess:
    """One ``fprimepy run`` process whose output lines are collected as they come."""

    def __init__(self, args: Sequence[str], cwd: Path) -> None:
        env = {**os.environ, "PYTHONUNBUFFERED": "1", "COLUMNS": "400"}
        self.proc = subprocess.Popen(
            [sys.executable, "-u", "-m", "fprimepy.cli", *args],
            cwd=cwd,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
            env=env,
        )
        self.lines: list[str] = []
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()

    def _read(self) -> None:
        assert self.proc.stdout is not None
        for line in self.proc.stdout:
            self.lines.append(line.rstrip("\n"))

    def count(self, text: str) -> int:
        return sum(text in line for line in list(self.lines))

    def wait_for(self, text: str, within: float = 30.0, *, times: int = 1) -> None:
        # generous: three Python processes start at once, on a machine that may be busy
        deadline = time.monotonic() + within
        while self.count(text) < times:
            if self.proc.poll() is not None and not self._reader.is_alive():
                raise AssertionError(
                    f"process ended ({self.proc.returncode}) before {text!r}:\n" + self.output
                )
            if time.monotonic() > deadline:
                raise AssertionError(f"{text!r} not seen within {within} s:\n" + self.output)
            time.sleep(0.02)

    @property
    def output(self) -> str:
        return "\n".join(self.lines)

    def stop(self, within: float = 10.0) -> int:
        """SIGTERM (a clean stop), then SIGKILL if it does not end in time."""
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
        try:
            code = self.proc.wait(within)
        except subprocess.TimeoutExpired:
            self.kill()
            raise AssertionError(f"node did not stop within {within} s:\n" + self.output) from None
        self._close()
        return code

    def kill(self) -> None:
        if self.proc.poll() is None:
            self.proc.kill()
        self.proc.wait(5.0)
        self._close()

    def _close(self) -> None:
        self._reader.join(2.0)
        if self.proc.stdout is not None:
            self.proc.stdout.close()


@contextmanager
def processes() -> Iterator[list[NodeProcess]]:
    """Collects processes and kills whatever still runs at the end."""
    started: list[NodeProcess] = []
    try:
        yield started
    finally:
        for p in started:
            p.kill()
