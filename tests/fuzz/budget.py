"""The fuzzing budget shared by ``tests/fuzz``: hypothesis settings, and a bound on each example.

Every fuzz test asserts "an InputError (exit 2) or success, never another exception, never a hang":
the settings fix how many examples each test tries (derandomized, so that CI runs the same
examples every time, and with no example database written to the work tree), and :func:`bounded`
turns an example that runs longer than it should into a failure instead of a hang.

``FPRIMEPY_FUZZ_EXAMPLES=5000 pytest tests/fuzz`` searches longer, with new random examples each
run (a failure prints the example, shrunk).
"""

from __future__ import annotations

import os
import signal
from collections.abc import Iterator
from contextlib import contextmanager
from types import FrameType

from hypothesis import HealthCheck, settings

__all__ = ("EXAMPLES", "bounded", "fuzz")

#: examples per fuzz test: the whole of tests/fuzz stays well under a minute
EXAMPLES = int(os.environ.get("FPRIMEPY_FUZZ_EXAMPLES", "200"))

fuzz = settings(
    max_examples=EXAMPLES,
    deadline=None,
    database=None,
    derandomize="FPRIMEPY_FUZZ_EXAMPLES" not in os.environ,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)


class Hang(Exception):
    """An example ran past its bound."""


@contextmanager
def bounded(seconds: float = 10.0) -> Iterator[None]:
    """Fail (raise :class:`Hang`) if the block runs longer than ``seconds`` of wall time."""

    def alarm(signum: int, frame: FrameType | None) -> None:
        raise Hang(f"an example ran longer than {seconds} s")

    previous = signal.signal(signal.SIGALRM, alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
