"""Topologies: the YAML schema, loading and checks, and the running deployment."""

from fprimepy.topology.build import Connection, Topology, load_topology
from fprimepy.topology.deployment import CommandEntry, Deployment, StartError
from fprimepy.topology.schema import InstanceSpec, TopologySpec

__all__ = (
    "CommandEntry",
    "Connection",
    "Deployment",
    "InstanceSpec",
    "StartError",
    "Topology",
    "TopologySpec",
    "load_topology",
)
