"""Topologies: the YAML schema, loading and checks, the running deployment, its dictionary
(:mod:`~fprimepy.topology.dictionary`) and command sequences (:mod:`~fprimepy.topology.sequence`)."""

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
