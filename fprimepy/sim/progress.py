"""A progress bar for drawing pictures frame by frame (the animated GIF).

Like the synthesis's progress line (:mod:`fprimepy.synth.progress`) it is shown only once the work
has taken about a second, and only when stderr is a terminal: short renderings, pipes and tests
stay silent. The bar disappears when the rendering ends.
"""

from __future__ import annotations

import time
from types import TracebackType

from rich.console import Console
from rich.progress import (
    BarColumn,
    MofNCompleteColumn,
    Progress,
    TaskID,
    TextColumn,
    TimeRemainingColumn,
)

__all__ = ("RenderProgress",)


class RenderProgress:
    """Counts the frames of one rendering; a context manager.

    ``console`` defaults to stderr's; ``enabled=False`` never shows anything.
    """

    def __init__(
        self,
        total: int,
        what: str,
        *,
        delay: float = 1.0,
        console: Console | None = None,
        enabled: bool = True,
    ) -> None:
        self.total = total
        self.what = what
        self.delay = delay
        self.console = console or Console(stderr=True)
        self.enabled = enabled and self.console.is_terminal
        self.done = 0
        self.started = time.perf_counter()
        self.progress: Progress | None = None
        self._task: TaskID | None = None

    def __enter__(self) -> RenderProgress:
        self.started = time.perf_counter()
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        if self.progress is not None:
            self.progress.stop()
            self.progress = None

    @property
    def shown(self) -> bool:
        return self.progress is not None

    def advance(self, frames: int = 1) -> None:
        """``frames`` more are drawn."""
        self.done += frames
        if not self.enabled:
            return
        if self.progress is None:
            if time.perf_counter() - self.started < self.delay or self.done >= self.total:
                return
            self.progress = Progress(
                TextColumn("{task.description}"),
                BarColumn(),
                MofNCompleteColumn(),
                TextColumn("frames"),
                TimeRemainingColumn(),
                console=self.console,
                transient=True,
            )
            self.progress.start()
            self._task = self.progress.add_task(self.what, total=self.total, completed=self.done)
        assert self._task is not None
        self.progress.update(self._task, completed=self.done)
