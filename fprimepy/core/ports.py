"""Port types and the ports a component declares.

A *port type* is declared once, as a subclass of :class:`Port` whose annotations are its typed
arguments, with an optional return type::

    class Sched(Port):
        context: U32

    class Compute(Port, returns=F64):
        x: F64

A component declares *input* ports with a decorator on the handler (``@sync_input``,
``@guarded_input``, ``@async_input``) and *output* ports with :func:`output`. Every port is an array
(``size``, default 1); handlers receive the port index first, as in F Prime::

    @async_input(Sched, priority=10, queue_full="drop")
    def schedIn(self, index: int, context: int) -> None: ...

    valueOut = output(Value, size=2)
    ...
    self.valueOut(3.5)        # index 0
    self.valueOut[1](3.5)     # index 1
"""

from __future__ import annotations

import functools
import inspect
import typing
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, ClassVar, Generic, Literal, TypeVar, overload

from fprimepy.core.errors import UnconnectedPortError

__all__ = (
    "InputKind",
    "InputSpec",
    "OutputPort",
    "OutputSpec",
    "Port",
    "QueueFullPolicy",
    "async_input",
    "guarded_input",
    "output",
    "sync_input",
)

InputKind = Literal["sync", "guarded", "async"]
QueueFullPolicy = Literal["assert", "drop", "block", "hook"]
QUEUE_FULL_POLICIES: tuple[str, ...] = ("assert", "drop", "block", "hook")

P = TypeVar("P", bound="Port")
F = TypeVar("F", bound=Callable[..., Any])


class Port:
    """Base class of port types: subclass it with annotated arguments (and ``returns=`` a type)."""

    __port_returns__: ClassVar[Any] = None

    def __init_subclass__(cls, *, returns: Any = None, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        cls.__port_returns__ = returns

    @classmethod
    @functools.cache
    def arguments(cls) -> tuple[tuple[str, Any], ...]:
        """The port's ``(name, annotation)`` arguments in declaration order."""
        hints = typing.get_type_hints(cls, include_extras=True)
        own = [n for n in inspect.get_annotations(cls) if n in hints]
        return tuple((n, hints[n]) for n in own)


@dataclass(frozen=True)
class InputSpec:
    """An input port declared on a component class."""

    name: str
    port_type: type[Port]
    kind: InputKind
    handler: Callable[..., Any]
    size: int = 1
    priority: int = 0
    queue_full: QueueFullPolicy = "assert"
    special: str = (
        ""  # the F Prime special-port kind ("command recv", ...), or "" for a general port
    )


@dataclass(frozen=True)
class OutputSpec(Generic[P]):
    """An output port declared on a component class (``valueOut = output(Value)``)."""

    port_type: type[P]
    size: int = 1
    special: str = ""
    name: str = field(default="")

    def __set_name__(self, owner: type, name: str) -> None:
        object.__setattr__(self, "name", name)

    @overload
    def __get__(self, instance: None, owner: type) -> OutputSpec[P]: ...
    @overload
    def __get__(self, instance: object, owner: type) -> OutputPort: ...
    def __get__(self, instance: object | None, owner: type) -> OutputSpec[P] | OutputPort:
        if instance is None:
            return self
        # Components place their bound ports in the instance dict, which shadows this descriptor;
        # reaching here means the component's __init__ has not run.
        raise AttributeError(f"output port {self.name} is bound when the component is created")


def output(port_type: type[P], *, size: int = 1) -> OutputSpec[P]:
    """Declare an output port (an array of ``size`` ports) of type ``port_type``."""
    if size < 1:
        raise ValueError(f"port array size must be at least 1, not {size}")
    return OutputSpec(port_type, size)


def _input(
    kind: InputKind,
    port_type: type[Port],
    size: int,
    priority: int,
    queue_full: QueueFullPolicy,
) -> Callable[[F], F]:
    if queue_full not in QUEUE_FULL_POLICIES:
        raise ValueError(
            f"queue_full must be one of {', '.join(QUEUE_FULL_POLICIES)}, not {queue_full!r}"
        )

    def decorate(handler: F) -> F:
        spec = InputSpec(handler.__name__, port_type, kind, handler, size, priority, queue_full)
        handler.__fprimepy_input__ = spec  # type: ignore[attr-defined]
        return handler

    return decorate


def sync_input(port_type: type[Port], *, size: int = 1) -> Callable[[F], F]:
    """The decorated method handles a sync input port: it runs on the caller's task, at once."""
    return _input("sync", port_type, size, 0, "assert")


def guarded_input(port_type: type[Port], *, size: int = 1) -> Callable[[F], F]:
    """Like :func:`sync_input`, under the component's guard (shared by all guarded ports and commands)."""
    return _input("guarded", port_type, size, 0, "assert")


def async_input(
    port_type: type[Port],
    *,
    size: int = 1,
    priority: int = 0,
    queue_full: QueueFullPolicy = "assert",
) -> Callable[[F], F]:
    """The decorated method handles an async input port: calls are queued, highest priority first.

    ``queue_full`` is what happens when the queue is full, exactly as F Prime: ``assert`` (raise
    :class:`~fprimepy.core.errors.QueueFullError` in the sender), ``drop`` (count and discard),
    ``block`` (the sending component waits before its next message), ``hook`` (call the
    component's ``<port>_overflow_hook(index, *args)``).
    """
    return _input("async", port_type, size, priority, queue_full)


class _Unconnected:
    __slots__ = ("index", "instance", "port")

    def __init__(self, instance: str, port: str, index: int) -> None:
        self.instance, self.port, self.index = instance, port, index

    def __call__(self, *args: Any, **kwargs: Any) -> Any:
        raise UnconnectedPortError(self.instance, self.port, self.index)


class OutputPort(functools.partial[Any]):
    """A bound output port: calling it calls index 0; ``port[i]`` is the callable for index ``i``.

    It is a :class:`functools.partial` of the connected handler, so a sync port call costs little
    more than a direct method call.
    """

    array: list[Callable[..., Any]]
    spec: Any  # the OutputSpec (typed Any: an OutputSpec annotation would read as a descriptor)
    connected: list[bool]

    def __getitem__(self, index: int) -> Callable[..., Any]:
        return self.array[index]

    def __len__(self) -> int:
        return len(self.array)

    def is_connected(self, index: int = 0) -> bool:
        return self.connected[index]


def bind_output(
    spec: OutputSpec[Any],
    instance_name: str,
    targets: list[Callable[..., Any] | None],
) -> OutputPort:
    """The :class:`OutputPort` of ``spec`` whose index ``i`` calls ``targets[i]`` (``None``: unconnected)."""
    array: list[Callable[..., Any]] = [
        t if t is not None else _Unconnected(instance_name, spec.name, i)
        for i, t in enumerate(targets)
    ]
    bound = OutputPort(array[0])
    bound.array = array
    bound.spec = spec
    bound.connected = [t is not None for t in targets]
    return bound
