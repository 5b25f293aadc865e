"""Mesh quality: topology, triangle shape, distances to a reference."""

from ._topology import Topology, mesh_topology

__all__ = ["Topology", "mesh_topology"]
