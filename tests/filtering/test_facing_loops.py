"""join_facing_loops: two boundary loops facing each other across a concave junction are joined
by one strip (one closed shell, not two back to back); shapes made of boxes (a column on a
slab, a plus-shaped profile, a frame) come out whole and of their true genus."""

from __future__ import annotations

import numpy as np
import pytest

import crustmesh
from crustmesh.datasets import box_union
from crustmesh.filtering._facing_loops import facing_loop_pairs, join_facing_loops
from crustmesh.filtering._strays import merge_stray_pieces
from crustmesh.quality import mesh_topology, sample_surface

from ._checks import assert_output_rules, signed_volume

pytestmark = pytest.mark.usefixtures("native")


# name: (boxes, genus); a slab with a column on it, one with a column above and a narrower one
# below (block.mat's layout), a plus-shaped and a T-shaped profile, a square frame, an
# arch standing on a slab.
SHAPES = {
    "column_slab": ([[(0, 0, 0), (2, 2, 0.5)], [(0.6, 0.6, 0.5), (1.4, 1.4, 1.2)]], 0),
    "two_columns": ([[(0, 0, 0), (2, 2, 0.6)], [(0.5, 0.5, 0.6), (1.5, 1.5, 1.3)],
                     [(0.7, 0.5, -0.7), (1.5, 1.3, 0)]], 0),
    "plus": ([[(0, 0.8, 0), (2.4, 1.6, 0.6)], [(0.8, 0, 0), (1.6, 2.4, 0.6)]], 0),
    "tee": ([[(0, 1.4, 0), (2, 2, 0.8)], [(0.7, 0, 0), (1.3, 1.4, 0.8)]], 0),
    "frame": ([[(0, 0, 0), (2, 0.5, 0.5)], [(0, 1.5, 0), (2, 2, 0.5)],
               [(0, 0, 0), (0.5, 2, 0.5)], [(1.5, 0, 0), (2, 2, 0.5)]], 1),
    "arch": ([[(0, 0, 0), (3, 1, 0.4)], [(0.3, 0.2, 0.4), (0.9, 0.8, 1.2)],
              [(2.1, 0.2, 0.4), (2.7, 0.8, 1.2)], [(0.3, 0.2, 1.2), (2.7, 0.8, 1.6)]], 1),
}


@pytest.mark.parametrize("name", sorted(SHAPES))
@pytest.mark.parametrize("n", [3000, 12000])
def test_box_shapes_whole_and_of_their_genus(name, n):
    boxes, genus = SHAPES[name]
    vertices, faces = box_union(boxes)
    points, _ = sample_surface(vertices, faces, n, rng=np.random.default_rng(n))
    mesh = crustmesh.reconstruct(points)
    topo = assert_output_rules(mesh.vertices, mesh.faces)
    assert topo.is_watertight, topo.n_boundary_edges
    assert topo.n_components == 1
    assert topo.genus == genus
    # Measured: 0-4 samples of 3,000-12,000 in no face, next to the sharp edges, as on the
    # benchmark's sharp shapes (with or without the facing-loop step).
    assert len(mesh.vertices) - topo.n_vertices_used <= 0.002 * n
    assert signed_volume(mesh.vertices, mesh.faces) > 0


def _cut_junction(seed):
    """A column on a slab, reconstructed, with the faces that join the column's walls (z > 0.5)
    to the slab taken out: two pieces whose loops face each other a spacing apart."""
    vertices, faces = box_union(SHAPES["column_slab"][0])
    points, _ = sample_surface(vertices, faces, 4000, rng=np.random.default_rng(seed))
    mesh = crustmesh.reconstruct(points, "crust")
    up = mesh.vertices[:, 2] > 0.5 + 1e-9
    across = up[mesh.faces].any(axis=1) & ~up[mesh.faces].all(axis=1)
    return mesh.vertices, mesh.faces[~across], mesh.faces


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_facing_loops_across_a_junction_joined_by_one_strip(seed):
    points, faces, candidates = _cut_junction(seed)
    cut = mesh_topology(faces, len(points))
    assert cut.n_components == 2 and cut.n_boundary_loops == 2
    pairs = facing_loop_pairs(points, faces, 200)
    assert len(pairs) == 1
    joined = join_facing_loops(points, faces, candidates, max_edges=200)
    assert joined.n_loops == 2
    result = np.concatenate([faces[joined.keep], joined.faces])
    strays = merge_stray_pieces(points, result)  # puts back the samples the strip left out
    result = strays.faces(result)
    topo = assert_output_rules(points, result)
    assert topo.is_watertight and topo.n_components == 1 and topo.genus == 0
    # every sample of the uncut mesh is a vertex again
    assert topo.n_vertices_used == mesh_topology(candidates, len(points)).n_vertices_used
    assert signed_volume(points, result) > 0


def test_loops_of_one_component_are_not_paired():
    # An arch on a slab with the junction of one leg cut: its two loops face each other as at
    # the column above, but the arch still holds the leg to the slab (a strip would make a
    # handle, which this step does not decide); with both legs cut, both pairs are found.
    vertices, faces = box_union(SHAPES["arch"][0])
    points, _ = sample_surface(vertices, faces, 6000, rng=np.random.default_rng(5))
    mesh = crustmesh.reconstruct(points, "crust")
    points, faces = mesh.vertices, mesh.faces
    up = points[faces, 2] > 0.4 + 1e-9
    across = up.any(axis=1) & ~up.all(axis=1)
    left = (points[faces, 0] < 1.5).all(axis=1)
    one_cut, two_cuts = faces[~(across & left)], faces[~across]
    one, two = mesh_topology(one_cut, len(points)), mesh_topology(two_cuts, len(points))
    assert (one.n_components, one.n_boundary_loops) == (1, 2)
    assert (two.n_components, two.n_boundary_loops) == (2, 4)
    assert facing_loop_pairs(points, one_cut, 200) == []
    assert len(facing_loop_pairs(points, two_cuts, 200)) == 2


def test_block_bottom_column_joined_to_the_slab(shared_file):
    # block.mat: the bottom column's open end and the slab's opening around it (loops of 56 and
    # 53 edges) face each other; joined, the block is one closed shell of genus 3, and every
    # candidate is still counted once, kept or under the rule that removed it.
    from crustmesh.filtering import filter_crust
    from crustmesh.io import read_points

    cloud = read_points(shared_file("block.mat")).points
    crust = crustmesh.reconstruct(cloud, "crust", filter=None)
    result = filter_crust(crust.vertices, crust.faces, crust.vertex_data["pole_vector"])
    assert result.n_loops_joined >= 2
    topo = assert_output_rules(crust.vertices, result.faces, result.source)
    assert topo.is_watertight and topo.n_components == 1 and topo.genus == 3
    assert topo.n_vertices_used == len(crust.vertices)
    kept = result.source >= 0
    assert sum(result.removed.values()) + kept.sum() == len(crust.faces)
    assert len(np.unique(result.source[kept])) == kept.sum()
    mesh = crustmesh.reconstruct(cloud, "crust")
    assert mesh.diagnostics.n_loops_joined == result.n_loops_joined
    assert mesh.diagnostics.n_holes_filled >= mesh.diagnostics.n_loops_joined
