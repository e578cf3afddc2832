"""Demo components of the reference deployment ``topologies/ref.yaml``."""

from components.demo.counter import Counter
from components.demo.recorder import Recorder
from components.demo.signal_gen import SignalGen, SignalType, Value

__all__ = ("Counter", "Recorder", "SignalGen", "SignalType", "Value")
