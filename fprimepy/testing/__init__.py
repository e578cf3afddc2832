"""Unit-testing one component in isolation (F Prime's tester idioms), and pytest fixtures."""

from fprimepy.testing.harness import CmdResponseRecord, ComponentHarness, History, PortCall

__all__ = ("CmdResponseRecord", "ComponentHarness", "History", "PortCall")
