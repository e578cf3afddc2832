"""Errors of the component runtime. Every message names the objects involved."""

from __future__ import annotations

from fprimepy.errors import FprimepyError, InputError, RuntimeFault

__all__ = (
    "CommandError",
    "DefinitionError",
    "GuardReentryError",
    "PortError",
    "QueueFullError",
    "UnconnectedPortError",
)


class DefinitionError(InputError, TypeError):
    """A component class breaks a rule of F Prime's component model (raised when the class is defined)."""


class PortError(FprimepyError):
    """A port was used in a way its kind forbids."""


class UnconnectedPortError(PortError, RuntimeFault):
    """An output port was called but nothing is connected to that index."""

    def __init__(self, instance: str, port: str, index: int) -> None:
        self.instance, self.port, self.index = instance, port, index
        super().__init__(f"output port {instance}.{port}[{index}] is not connected")


class QueueFullError(PortError, RuntimeFault):
    """A message arrived at a full queue whose port policy is ``assert`` (F Prime: FW_ASSERT)."""

    def __init__(self, instance: str, port: str, depth: int) -> None:
        self.instance, self.port, self.depth = instance, port, depth
        super().__init__(
            f"queue of {instance} is full ({depth} messages): assert on {instance}.{port}"
        )


class GuardReentryError(PortError, RuntimeFault):
    """A guarded port or command was entered while the component's guard was held (F Prime deadlocks)."""

    def __init__(self, instance: str, port: str) -> None:
        self.instance, self.port = instance, port
        super().__init__(
            f"guarded {instance}.{port} entered while {instance}'s guard is held "
            "(a re-entrant guarded call deadlocks in F Prime)"
        )


class CommandError(FprimepyError):
    """Raised by a command handler to answer with a response other than OK.

    ``raise CommandError(CmdResponse.VALIDATION_ERROR, "gain must be positive")``.
    """

    def __init__(self, response: int, reason: str = "") -> None:
        self.response = response
        self.reason = reason
        super().__init__(reason or str(response))
