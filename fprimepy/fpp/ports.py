"""Port types as FPP: F Prime's framework ports by their ``Fw``/``Svc`` names, the others defined.

A port type whose arguments or return type have no FPP equivalent (``Any``, ``bytes``, a Python
object) is exported as FPP's ``serial`` port kind wherever it is used: a serial port connects to
a serial port and carries the data as bytes.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from fprimepy.core.ports import Port
from fprimepy.fpp.names import annotation, ident, qualified
from fprimepy.fpp.symbols import FRAMEWORK_PORTS, Symbols
from fprimepy.fpp.types import fpp_type

__all__ = ("PortCatalog",)


@dataclass
class PortCatalog:
    """The port types a topology uses: how each is referenced, and the definitions to export."""

    symbols: Symbols
    definitions: dict[tuple[str, ...], list[str]] = field(default_factory=dict)
    serial: dict[type[Port], str] = field(default_factory=dict)

    def ref(self, port_type: type[Port]) -> str:
        """How a port instance names its type: ``Fw.Cmd``, ``fprimepy.components.demo.Value`` or ``serial``."""
        if port_type in FRAMEWORK_PORTS:
            return qualified(FRAMEWORK_PORTS[port_type])
        if port_type in self.serial:
            return "serial"
        name = self.symbols.name(port_type, "port type")
        if name in self.definitions:
            return qualified(name)
        try:
            params = ", ".join(
                f"{ident(arg, 'port argument')}: {fpp_type(annotation_, self.symbols)}"
                for arg, annotation_ in port_type.arguments()
            )
            returns = port_type.__port_returns__
            result = f" -> {fpp_type(returns, self.symbols)}" if returns is not None else ""
        except TypeError as exc:
            self.serial[port_type] = str(exc)
            return "serial"
        doc = str(vars(port_type).get("__doc__") or "").strip().split("\n\n")[0]
        signature = f"({params})" if params else ""
        self.definitions[name] = [
            *annotation(doc),
            f"port {ident(name[-1], 'port type')}{signature}{result}",
        ]
        return qualified(name)
