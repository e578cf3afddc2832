"""Distributed deployments: a topology's instances split over nodes (processes, machines), the
connections between nodes carried over Zenoh.

::

    assign_nodes("gen/topology.yaml", "gen/split.yaml")     # each robot on its own node
    # fprimepy run gen/split.yaml --node ground
    # fprimepy run gen/split.yaml --node rescap
"""

from fprimepy.transport.assign import assign_nodes
from fprimepy.transport.codec import WIRE_VERSION, PortCodec, WireError
from fprimepy.transport.config import NodeConfig, NodesFile, read_nodes_file, zenoh_config
from fprimepy.transport.errors import (
    CallTimeoutError,
    PeerUnavailableError,
    RemoteCallError,
    TransportError,
)
from fprimepy.transport.link import LinkStatistics, NodeLink, link_of
from fprimepy.transport.monitor import TransportMonitor
from fprimepy.transport.partition import DEFAULT_NODE, NodePlan, plan_node

__all__ = (
    "DEFAULT_NODE",
    "WIRE_VERSION",
    "CallTimeoutError",
    "LinkStatistics",
    "NodeConfig",
    "NodeLink",
    "NodePlan",
    "NodesFile",
    "PeerUnavailableError",
    "PortCodec",
    "RemoteCallError",
    "TransportError",
    "TransportMonitor",
    "WireError",
    "assign_nodes",
    "link_of",
    "plan_node",
    "read_nodes_file",
    "zenoh_config",
)
