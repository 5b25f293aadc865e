"""crustmesh."""
