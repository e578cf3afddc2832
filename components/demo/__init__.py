"""Demo components of the reference deployment ``topologies/ref.yaml``."""

from fprimepy.components.demo.counter import Counter
from fprimepy.components.demo.recorder import Recorder
from fprimepy.components.demo.signal_gen import SignalGen, SignalType, Value

__all__ = ("Counter", "Recorder", "SignalGen", "SignalType", "Value")
