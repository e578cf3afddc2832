"""A rich progress line for long fixpoint runs: shown only once a run has taken about a second.

Short runs (every test) stay silent; a long run shows the outer round, the goal, the Y step and the
size of the winning-set BDD on stderr, and the line disappears when the run ends.
"""

from __future__ import annotations

import time
from types import TracebackType

from rich.console import Console
from rich.status import Status

__all__ = ("FixpointProgress",)


class FixpointProgress:
    """A context manager whose instances are the solver's progress hook."""

    def __init__(
        self, enabled: bool = True, *, delay: float = 1.0, console: Console | None = None
    ) -> None:
        self.enabled = enabled
        self.delay = delay
        self.console = console or Console(stderr=True)
        self.started = time.perf_counter()
        self.status: Status | None = None
        self.updates = 0

    def __enter__(self) -> FixpointProgress:
        self.started = time.perf_counter()
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        if self.status is not None:
            self.status.stop()
            self.status = None

    def __call__(self, phase: str, round_: int, goal: int, y_steps: int, z_nodes: int) -> None:
        self.updates += 1
        if not self.enabled:
            return
        if self.status is None:
            if time.perf_counter() - self.started < self.delay:
                return
            self.status = Status("", console=self.console, spinner="dots")
            self.status.start()
        elapsed = time.perf_counter() - self.started
        self.status.update(
            f"{phase}: round {round_}, goal {goal + 1}, {y_steps} Y steps, "
            f"|Z| = {z_nodes} nodes, {elapsed:.1f} s"
        )
