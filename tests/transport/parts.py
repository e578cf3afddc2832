"""Small components for the transport tests: a client on one node, a server on another."""

from __future__ import annotations

from typing import Any

from fprimepy import (
    I32,
    U32,
    ActiveComponent,
    PassiveComponent,
    Port,
    async_input,
    output,
    sync_input,
)


class Add(Port, returns=I32):
    a: I32
    b: I32


class Count(Port):
    n: U32


class Echo(Port, returns=U32):
    n: U32


class Client(PassiveComponent):
    """Calls the server: ``addOut`` (sync, with a result), ``countOut`` (async), and answers the
    server's ``echoIn`` calls back into this node."""

    addOut = output(Add)
    countOut = output(Count, size=2)

    def __init__(self, name: str, **kwargs: Any) -> None:
        super().__init__(name, **kwargs)
        self.echoed: list[int] = []

    @sync_input(Echo)
    def echoIn(self, index: int, n: int) -> int:
        self.echoed.append(n)
        return n + 1


class Server(ActiveComponent):
    """``addIn`` adds (and, when ``a`` is negative, first calls back the client's ``echoIn``);
    ``countIn[0]`` drops on a full queue, ``countIn[1]`` asserts."""

    echoOut = output(Echo)

    def __init__(self, name: str, **kwargs: Any) -> None:
        super().__init__(name, **kwargs)
        self.counts: list[int] = []
        self.strict: list[int] = []

    @sync_input(Add)
    def addIn(self, index: int, a: int, b: int) -> int:
        if a < 0:
            return int(self.echoOut(-a)) + b
        if b == 0:
            raise ZeroDivisionError("b must not be 0")
        return a + b

    @async_input(Count, queue_full="drop")
    def countIn(self, index: int, n: int) -> None:
        self.counts.append(n)

    @async_input(Count, queue_full="assert")
    def strictIn(self, index: int, n: int) -> None:
        self.strict.append(n)
