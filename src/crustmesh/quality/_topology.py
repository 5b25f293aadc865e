"""Combinatorial topology of a triangle mesh: edges, boundary loops, manifoldness, genus."""

from __future__ import annotations

import logging
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from .._components import vertex_components
from .._validation import as_faces
from ..delaunay import native_module
from ..errors import InputError, InputTypeError

logger = logging.getLogger(__name__)

__all__ = ["Topology", "mesh_topology"]


@dataclass(frozen=True, repr=False)
class Topology:
    """Combinatorial facts about a triangle mesh, as returned by `mesh_topology`.

    Attributes
    ----------
    n_vertices_used : int
        Vertices referenced by at least one face.
    n_edges : int
        Distinct undirected edges of the non-degenerate faces.
    n_faces : int
        All faces, degenerate ones included.
    n_boundary_edges : int
        Edges in exactly one face.
    boundary_loops : list of (L,) ndarray of int64
        The boundary edges chained into loops, one array of vertex indices per loop, in walking
        order (loop ``[a, b, c]`` has edges a-b, b-c, c-a). On an oriented mesh each loop runs in
        the direction its faces traverse it. Loops touching at a pinched vertex stay separate.
        Sorted by decreasing length. Only next to non-manifold edges, where a vertex ends an odd
        number of boundary edges, can a chain stay open: its array then lists L + 1 vertices for
        its L edges, and starts and ends at non-manifold vertices.
    n_boundary_loops : int
        ``len(boundary_loops)``.
    n_nonmanifold_edges : int
        Edges in more than two faces.
    nonmanifold_vertices : (V,) ndarray of int64
        Vertices whose incident faces do not form one fan (a disk or a half-disk): pinched
        ("bowtie") vertices and the endpoints of non-manifold edges. Sorted.
    n_components : int
        Connected components of the used vertices, two vertices being connected when they share a
        face (vertex connectivity; two cones touching only at their apex are one component).
    euler_characteristic : int
        V_used - E + F over the non-degenerate faces.
    genus : int or None
        Sum over components of g = (2 - chi - b) / 2, with chi and b the component's Euler
        characteristic and boundary loop count. None unless the mesh is manifold and orientable.
    n_duplicate_faces : int
        Faces whose vertex set repeats an earlier face (each extra copy counts once).
    n_degenerate_faces : int
        Faces with a repeated vertex index. Zero-area faces with distinct indices are a geometric
        matter, see `crustmesh.quality.face_quality`.
    is_oriented : bool
        Every edge in exactly two faces is traversed in opposite directions by them.
    is_orientable : bool or None
        Whether the faces could be re-oriented consistently; None when the mesh is not manifold.
    is_manifold : bool
        No non-manifold edges or vertices, no degenerate and no duplicate faces.
    is_watertight : bool
        Manifold, at least one face, and no boundary edges.
    """

    n_vertices_used: int
    n_edges: int
    n_faces: int
    n_boundary_edges: int
    boundary_loops: list[np.ndarray] = field(compare=False)
    n_nonmanifold_edges: int = 0
    nonmanifold_vertices: np.ndarray = field(
        default_factory=lambda: np.empty(0, np.int64), compare=False
    )
    n_components: int = 0
    euler_characteristic: int = 0
    genus: int | None = None
    n_duplicate_faces: int = 0
    n_degenerate_faces: int = 0
    is_oriented: bool = True
    is_orientable: bool | None = None
    is_manifold: bool = True
    is_watertight: bool = False

    @property
    def n_boundary_loops(self) -> int:
        """Number of boundary loops."""
        return len(self.boundary_loops)

    @property
    def n_nonmanifold_vertices(self) -> int:
        """Number of non-manifold vertices."""
        return len(self.nonmanifold_vertices)

    def as_dict(self, include_arrays: bool = True) -> dict[str, Any]:
        """Return the facts as a JSON-ready dict of plain Python values.

        Parameters
        ----------
        include_arrays : bool
            Include ``boundary_loops`` (lists of vertex indices) and ``nonmanifold_vertices``.
            Without them the dict stays small for badly broken meshes; the counts and
            ``boundary_loop_lengths`` are always there.

        Returns
        -------
        dict
        """
        out: dict[str, Any] = {
            "n_vertices_used": self.n_vertices_used,
            "n_edges": self.n_edges,
            "n_faces": self.n_faces,
            "n_boundary_edges": self.n_boundary_edges,
            "n_boundary_loops": self.n_boundary_loops,
            "boundary_loop_lengths": [len(loop) for loop in self.boundary_loops],
            "n_nonmanifold_edges": self.n_nonmanifold_edges,
            "n_nonmanifold_vertices": self.n_nonmanifold_vertices,
            "n_components": self.n_components,
            "euler_characteristic": self.euler_characteristic,
            "genus": self.genus,
            "n_duplicate_faces": self.n_duplicate_faces,
            "n_degenerate_faces": self.n_degenerate_faces,
            "is_oriented": self.is_oriented,
            "is_orientable": self.is_orientable,
            "is_manifold": self.is_manifold,
            "is_watertight": self.is_watertight,
        }
        if include_arrays:
            out["boundary_loops"] = [loop.tolist() for loop in self.boundary_loops]
            out["nonmanifold_vertices"] = self.nonmanifold_vertices.tolist()
        return out

    def __repr__(self) -> str:
        items = self.as_dict(include_arrays=False)
        lengths = items.pop("boundary_loop_lengths")
        if lengths:
            shown = ", ".join(str(n) for n in lengths[:8]) + (", ..." if len(lengths) > 8 else "")
            items["n_boundary_loops"] = f"{len(lengths)} (lengths {shown})"
        if self.n_nonmanifold_vertices:
            shown = ", ".join(str(v) for v in self.nonmanifold_vertices[:8])
            more = ", ..." if self.n_nonmanifold_vertices > 8 else ""
            items["n_nonmanifold_vertices"] = f"{self.n_nonmanifold_vertices} ({shown}{more})"
        width = max(len(k) for k in items)
        body = "\n".join(f"  {k.rjust(width)}: {v}" for k, v in items.items())
        return f"Topology(\n{body}\n)"


def _components(n_nodes: int, rows: np.ndarray, cols: np.ndarray) -> tuple[int, np.ndarray]:
    """Return the connected components of an undirected graph given as edge lists."""
    if n_nodes == 0:
        return 0, np.empty(0, np.int64)
    graph = coo_matrix(
        (np.ones(len(rows), np.int8), (rows, cols)), shape=(n_nodes, n_nodes)
    ).tocsr()
    n, labels = connected_components(graph, directed=True, connection="weak")
    return int(n), labels.astype(np.int64, copy=False)


def _list_rank(nxt: np.ndarray) -> np.ndarray:
    """Count the steps from each node to the end of its list, by pointer jumping.

    ``nxt[i] == i`` marks the last node of a list; every other chain must end in one.
    """
    nxt = nxt.copy()
    dist = (nxt != np.arange(len(nxt))).astype(np.int64)
    while True:
        nn = nxt[nxt]
        if np.array_equal(nn, nxt):
            return dist
        dist = dist + dist[nxt]
        nxt = nn


def _boundary_loops(
    edges: np.ndarray,
    b_edges: np.ndarray,
    b_dir: np.ndarray,
    end_fan: np.ndarray,
) -> list[np.ndarray]:
    """Chain the boundary edges into ordered loops.

    Parameters
    ----------
    edges : (E, 2) ndarray of int64
        Undirected edges, ``edges[:, 0] < edges[:, 1]``.
    b_edges : (m,) ndarray of int64
        Indices of the boundary edges into `edges`.
    b_dir : (m,) ndarray of bool
        True when the boundary edge's face traverses it from ``edges[e, 0]`` to ``edges[e, 1]``.
    end_fan : (2 m,) ndarray of int64
        For end ``2 i + s`` of boundary edge i (at vertex ``edges[b_edges[i], s]``), a label of
        the fan around that vertex that the edge bounds.

    Notes
    -----
    At each end vertex a boundary edge is paired with the other boundary edge that ends the same
    fan (the same fan label), so loops touching at a pinched vertex stay separate. Ends
    that cannot be paired inside a fan (next to non-manifold edges) are paired within their vertex,
    and an end left over after that ends an open chain.
    """
    m = len(b_edges)
    if m == 0:
        return []
    # Edge ends: end 2i + s is boundary edge i at its vertex edges[b_edges[i], s].
    ends_vertex = edges[b_edges].reshape(-1)
    partner = np.full(2 * m, -1, np.int64)
    remaining = np.arange(2 * m)
    for key in (end_fan, ends_vertex):
        if len(remaining) == 0:
            break
        k = key[remaining]
        order = np.argsort(k, kind="stable")
        srt = remaining[order]
        ks = k[order]
        # Rank within each group of equal keys; pair ranks (0, 1), (2, 3), ...
        starts = np.r_[0, np.flatnonzero(ks[1:] != ks[:-1]) + 1]
        group_len = np.diff(np.r_[starts, len(ks)])
        rank = np.arange(len(ks)) - np.repeat(starts, group_len)
        first = (rank % 2 == 0) & (rank + 1 < np.repeat(group_len, group_len))
        i0 = np.flatnonzero(first)
        partner[srt[i0]] = srt[i0 + 1]
        partner[srt[i0 + 1]] = srt[i0]
        remaining = srt[partner[srt] < 0]
    # Directed boundary edges: node 2i + d walks boundary edge i starting from its end d. It
    # leaves through end 2i + 1 - d, whose partner end 2j + s is where the walk enters edge j, so
    # the next node is 2j + s itself. An unpaired end makes the node the last of an open chain.
    node = np.arange(2 * m)
    p = partner[2 * (node // 2) + (1 - node % 2)]
    nxt = np.where(p >= 0, p, node)
    # Underlying loops (undirected): edges joined through their paired ends.
    n_loop, loop = _components(m, node // 2, np.where(partner >= 0, partner // 2, node // 2))
    # Each loop is walked by two orbits (one per direction); keep the one that contains the
    # loop's first edge in its face's direction.
    n_orb, orbit = _components(2 * m, node, nxt)
    first_edge = np.full(n_loop, m, np.int64)
    np.minimum.at(first_edge, loop, np.arange(m))
    start_node = 2 * first_edge + np.where(b_dir[first_edge], 0, 1)
    keep_orbit = np.zeros(n_orb, bool)
    keep_orbit[orbit[start_node]] = True
    kept = keep_orbit[orbit]
    is_open = np.zeros(n_orb, bool)
    is_open[orbit[nxt == node]] = True
    # Cut closed orbits just before their start node, then rank by the distance to the end.
    is_start = np.zeros(2 * m, bool)
    is_start[start_node] = True
    cut = (is_start[nxt] & ~is_open[orbit]) | ~kept
    dist = _list_rank(np.where(cut, node, nxt))
    sel = np.flatnonzero(kept)
    sel_loop = loop[sel // 2]
    sel = sel[np.lexsort((-dist[sel], sel_loop))]
    sel_loop = loop[sel // 2]
    tail_vertex = edges[b_edges[sel // 2], sel % 2]
    split = np.flatnonzero(np.diff(sel_loop)) + 1
    loops = np.split(tail_vertex, split)
    # An open chain (only next to non-manifold elements) also gets the head of its last edge.
    last_nodes = sel[np.r_[split - 1, len(sel) - 1]]
    for i in np.flatnonzero(is_open[orbit[last_nodes]]):
        last = last_nodes[i]
        head = edges[b_edges[last // 2], 1 - last % 2]
        loops[i] = np.r_[loops[i], head]
    loops.sort(key=len, reverse=True)
    return loops


def _edge_table(good: np.ndarray, n: int) -> tuple[np.ndarray, ...]:
    """Return the edges of `good` (K, 3) faces of distinct indices (NumPy's `edge_table`).

    Returns
    -------
    eid : (3K,) ndarray of int64
        The edge of each half-edge h = 3 f + j, ``good[f, j] -> good[f, (j + 1) % 3]``.
    edges : (E, 2) ndarray of int64
        ``lo < hi``, in lexicographic order.
    count : (E,) ndarray of int64
        Half-edges per edge.
    first_half : (E,) ndarray of int64
        One half-edge of each edge.
    twin : (3K,) ndarray of int64
        The other half of an edge in exactly two faces, else -1.
    n_misoriented : int
        Edges in exactly two faces that both traverse in the same direction.
    n_duplicate : int
        Faces whose vertex set repeats an earlier face (each extra copy counts once).
    """
    tail = good.reshape(-1)
    head = good[:, [1, 2, 0]].reshape(-1)
    lo = np.minimum(tail, head)
    hi = np.maximum(tail, head)
    key = lo * n + hi
    n_half = len(key)
    if n_half and float(n) * n * n_half < 2.0**62:
        # Pack the half-edge index into the key: a plain sort is several times faster than an
        # argsort of the same length.
        packed = np.sort(key * n_half + np.arange(n_half))
        order = packed % n_half
        ks = packed // n_half
        del packed
    else:
        order = np.argsort(key)
        ks = key[order]
    new = np.empty(len(ks), bool)
    if len(ks):
        new[0] = True
        np.not_equal(ks[1:], ks[:-1], out=new[1:])
    edge_of_sorted = np.cumsum(new) - 1
    n_edges = int(edge_of_sorted[-1] + 1) if len(ks) else 0
    eid = np.empty(len(ks), np.int64)
    eid[order] = edge_of_sorted
    first_half = order[new]
    edges = np.stack([lo[first_half], hi[first_half]], axis=1)
    count = np.bincount(eid, minlength=n_edges)
    twin = np.full(n_half, -1, np.int64)
    starts = np.flatnonzero(new)
    pair = starts[count[eid[order[starts]]] == 2]
    twin[order[pair]] = order[pair + 1]
    twin[order[pair + 1]] = order[pair]
    n_forward = np.bincount(eid[_forward(good)], minlength=n_edges)
    n_misoriented = int(np.count_nonzero(n_forward[count == 2] != 1))
    # Duplicate faces: the same vertex set. A face's key is the smallest (edge id, opposite
    # vertex) pair over its three edges, which does not depend on the order of its indices.
    if len(good) and n_edges * n < 2**62:
        e3 = eid.reshape(-1, 3)
        opposite = good[:, [2, 0, 1]]
        fkey = np.sort(np.min(e3 * n + opposite, axis=1))
        n_duplicate = int(np.count_nonzero(fkey[1:] == fkey[:-1]))
    elif len(good):
        srt = np.sort(good, axis=1)
        n_duplicate = int(len(good) - len(np.unique(srt, axis=0)))
    else:
        n_duplicate = 0
    return eid, edges, count, first_half, twin, n_misoriented, n_duplicate


def _forward(good: np.ndarray) -> np.ndarray:
    """Return (3K,) bool: half-edge h = 3 f + j runs from the smaller to the larger index."""
    return good.reshape(-1) < good[:, [1, 2, 0]].reshape(-1)


def _fans_oriented(
    good: np.ndarray,
    twin: np.ndarray,
    edges: np.ndarray,
    b_edges: np.ndarray,
    n: int,
) -> tuple[np.ndarray, np.ndarray] | None:
    """Find the vertices with more than one fan, on an oriented mesh without non-manifold edges.

    Corner c = 3 f + j sits at vertex ``good[f, j]`` and owns the outgoing half-edge c. Rotating
    about its vertex, c moves to the corner, at the same vertex, of the face across that
    half-edge; a corner whose outgoing half-edge is on the boundary ends an open fan, and one
    whose incoming half-edge is on the boundary starts one. A vertex with b boundary edges has
    b / 2 open fans, so it is a single fan iff b <= 2 and one walk, from its fan start (or from
    any corner when b = 0), visits all its corners. Native when built; else all vertices walk
    together, which costs the largest valence in steps, each over the vertices still walking.

    Returns
    -------
    (fans_per_vertex, end_fan) or None
        ``fans_per_vertex`` (n,) is 1 or 2 ("more than one"), 0 for unused vertices; ``end_fan``
        labels the boundary edge ends by their vertex, which pairs them correctly when no
        vertex ends more than two boundary edges. None when some vertex ends four or more
        boundary edges: the caller then uses the general method.
    """
    b_per_vertex = np.bincount(edges[b_edges].reshape(-1), minlength=n)
    if len(b_per_vertex) and b_per_vertex.max() > 2:
        return None
    end_fan = edges[b_edges].reshape(-1).astype(np.int64)
    native = native_module()
    if native is not None:
        return np.asarray(native.oriented_fans(good, twin, n)), end_fan
    tail = good.reshape(-1)
    corner = np.arange(len(tail))
    has_twin = twin >= 0
    rot = np.where(has_twin, 3 * (twin // 3) + (twin % 3 + 1) % 3, corner)
    # The incoming half-edge of corner c is the previous one of its face.
    incoming = 3 * (corner // 3) + (corner % 3 + 2) % 3
    is_start = ~has_twin[incoming]
    corners_per_vertex = np.bincount(tail, minlength=n)
    # One start per vertex: its fan start if it has one, else any corner.
    start = np.full(n, -1, np.int64)
    start[tail] = corner  # any corner (the last written wins)
    start[tail[is_start]] = corner[is_start]
    walkers = np.flatnonzero(corners_per_vertex > 0)
    first = start[walkers]
    cur = first.copy()
    visited = np.ones(len(walkers), np.int64)
    active = np.arange(len(walkers))
    while len(active):
        c = cur[active]
        nxt = rot[c]
        done = (nxt == first[active]) | (nxt == c)
        cur[active] = nxt
        active = active[~done]
        visited[active] += 1
    fans = np.zeros(n, np.int64)
    fans[walkers] = np.where(visited == corners_per_vertex[walkers], 1, 2)
    return fans, end_fan


def _fans_general(
    edges: np.ndarray,
    eid: np.ndarray,
    forward: np.ndarray,
    b_edges: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """Count the fans per vertex from the components of the vertex links (any mesh).

    Node 2 e + s stands for edge e seen from its endpoint ``edges[e, s]``; corner c = 3 f + j
    links the nodes of its outgoing half-edge c and its incoming half-edge 3 f + (j + 2) % 3.
    A non-manifold edge joins more than two link edges at its node, so its fans merge into one
    component (its endpoints are reported as non-manifold anyway).
    """
    n = int(edges.max()) + 1 if len(edges) else 0
    eid3 = eid.reshape(-1, 3)
    fwd3 = forward.reshape(-1, 3)
    node_out = (2 * eid3 + ~fwd3).reshape(-1)
    node_in = (2 * eid3 + fwd3)[:, [2, 0, 1]].reshape(-1)
    _, link_label = _components(2 * len(edges), node_out, node_in)
    n_link = int(link_label.max()) + 1 if len(link_label) else 0
    link_vertex = np.empty(n_link, np.int64)
    link_vertex[link_label] = edges.reshape(-1)
    fans_per_vertex = np.bincount(link_vertex, minlength=n)
    end_fan = link_label[(2 * b_edges[:, None] + np.arange(2)).reshape(-1)]
    return fans_per_vertex, end_fan


def mesh_topology(faces: ArrayLike, n_vertices: int) -> Topology:
    """Measure the combinatorial topology of a triangle mesh.

    Parameters
    ----------
    faces : (K, 3) array_like of int
        Triangles as rows of vertex indices.
    n_vertices : int
        Number of vertices the indices refer to (unused vertices are allowed).

    Returns
    -------
    Topology
        Counts, boundary loops, non-manifold elements, Euler characteristic, genus and the
        manifold / oriented / watertight flags; see `Topology` for the exact definitions.

    Raises
    ------
    ValueError
        If `faces` does not have shape (K, 3) or an index is outside ``[0, n_vertices)``.
    TypeError
        If `faces` does not hold integers.

    Notes
    -----
    The edges come from the native edge table (a counting sort of the 3K half-edges by their
    smaller end, which also counts the misoriented edges and the duplicate faces: a face whose
    edges are each in two faces repeats another iff its three twins lie in one face) or, without
    the native module, from one NumPy sort; then a walk around every
    vertex (native, or all vertices at once in NumPy; when the faces are not consistently
    oriented or an edge is non-manifold, the connected components of the vertex links), and
    the connected components of the vertices (`vertex_components`: a native union-find, or
    SciPy's sparse components; sparse components of the orientation double cover when the
    faces are not consistently oriented). Both paths give the same result.

    Degenerate faces (a repeated index) are counted in ``n_faces`` and ``n_degenerate_faces`` and
    make the mesh non-manifold, but they take no part in the edges, the links, the loops or the
    Euler characteristic.

    Examples
    --------
    >>> import numpy as np
    >>> tetra = np.array([[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]])
    >>> t = mesh_topology(tetra, 4)
    >>> t.euler_characteristic, t.genus, t.is_watertight
    (2, 0, True)
    """
    if isinstance(n_vertices, bool) or not isinstance(n_vertices, (int, np.integer)):
        raise InputTypeError(f"n_vertices must be an integer; got {n_vertices!r}")
    if n_vertices < 0:
        raise InputError(f"n_vertices must be >= 0; got {n_vertices}")
    n = int(n_vertices)
    tri = as_faces(faces, n)
    n_faces = len(tri)

    used = np.zeros(n, bool)
    used[tri.reshape(-1)] = True
    n_used = int(used.sum())

    degenerate = (tri[:, 0] == tri[:, 1]) | (tri[:, 1] == tri[:, 2]) | (tri[:, 2] == tri[:, 0])
    n_degenerate = int(degenerate.sum())
    good = tri[~degenerate] if n_degenerate else tri
    k = len(good)

    native = native_module()
    if native is not None and k:
        good = np.ascontiguousarray(good, dtype=np.int64)
        table = native.edge_table(good, n)
        eid, edges, count, first_half, twin = (np.asarray(table[name]) for name in (
            "edge_of_half", "edges", "count", "first_half", "twin"))
        n_misoriented, n_duplicate = table["n_misoriented"], table["n_duplicate_faces"]
        del table
    else:
        eid, edges, count, first_half, twin, n_misoriented, n_duplicate = _edge_table(good, n)
    n_edges = len(edges)

    boundary = count == 1
    nonmanifold_edge = count > 2
    n_boundary_edges = int(np.count_nonzero(boundary))
    n_nonmanifold_edges = int(np.count_nonzero(nonmanifold_edge))
    is_oriented = n_misoriented == 0

    # Fans around the vertices, and for each boundary edge end the fan it closes.
    b_edges = np.flatnonzero(boundary)
    b_half = first_half[b_edges]
    # Half-edge h = 3 f + j runs good[f, j] -> good[f, (j + 1) % 3].
    b_dir = good.reshape(-1)[b_half] < good.reshape(-1)[b_half - b_half % 3 + (b_half + 1) % 3]
    fans = None
    if n_nonmanifold_edges == 0 and is_oriented:
        fans = _fans_oriented(good, twin, edges, b_edges, n)
    forward = None
    if fans is None:
        forward = _forward(good)
        fans = _fans_general(edges, eid, forward, b_edges)
    fans_per_vertex, end_fan = fans
    bad_vertex = fans_per_vertex > 1
    if n_nonmanifold_edges:
        bad_vertex[edges[nonmanifold_edge].reshape(-1)] = True
    nonmanifold_vertices = np.flatnonzero(bad_vertex).astype(np.int64)

    # Components by vertex connectivity (every face, degenerate ones included); the labels are
    # 0, 1, ..., and each unused vertex is a component of its own.
    vlabel = vertex_components(n, tri)
    n_components = int(vlabel.max()) + 1 - (n - n_used) if n else 0

    # Boundary loops.
    loops = _boundary_loops(edges, b_edges, b_dir, end_fan)

    if n_degenerate:
        used_good = np.zeros(n, bool)
        used_good[good.reshape(-1)] = True
        chi = int(used_good.sum()) - n_edges + k
    else:
        chi = n_used - n_edges + k

    is_manifold = (
        n_nonmanifold_edges == 0
        and len(nonmanifold_vertices) == 0
        and n_degenerate == 0
        and n_duplicate == 0
    )
    is_orientable: bool | None = None
    genus: int | None = None
    if is_manifold:
        if not is_oriented and forward is None:
            forward = _forward(good)
        is_orientable = is_oriented or _orientable(eid, forward, count, k)
        if is_orientable and n_components == 1:
            genus = (2 - chi - len(loops)) // 2
        elif is_orientable and n_components:
            present = np.bincount(vlabel[used], minlength=n) > 0
            relabel = np.cumsum(present) - 1
            comp_of_vertex = np.full(n, -1, np.int64)
            comp_of_vertex[used] = relabel[vlabel[used]]
            v_c = np.bincount(comp_of_vertex[used], minlength=n_components)
            e_c = np.bincount(comp_of_vertex[edges[:, 0]], minlength=n_components)
            f_c = np.bincount(comp_of_vertex[good[:, 0]], minlength=n_components)
            b_c = np.bincount(
                comp_of_vertex[np.array([loop[0] for loop in loops], np.int64)],
                minlength=n_components,
            )
            twice_genus = 2 - (v_c - e_c + f_c) - b_c
            genus = int(twice_genus.sum() // 2)
        elif is_orientable:
            genus = 0
    is_watertight = is_manifold and n_faces > 0 and n_boundary_edges == 0
    logger.debug(
        "topology: %d faces, %d edges, %d boundary loops, chi %d", n_faces, n_edges, len(loops), chi
    )
    return Topology(
        n_vertices_used=n_used,
        n_edges=n_edges,
        n_faces=n_faces,
        n_boundary_edges=n_boundary_edges,
        boundary_loops=loops,
        n_nonmanifold_edges=n_nonmanifold_edges,
        nonmanifold_vertices=nonmanifold_vertices,
        n_components=n_components,
        euler_characteristic=chi,
        genus=genus,
        n_duplicate_faces=n_duplicate,
        n_degenerate_faces=n_degenerate,
        is_oriented=is_oriented,
        is_orientable=is_orientable,
        is_manifold=is_manifold,
        is_watertight=is_watertight,
    )


def _orientable(eid: np.ndarray, forward: np.ndarray, count: np.ndarray, k: int) -> bool:
    """Tell whether a manifold mesh's faces can be oriented consistently (double cover).

    Node 2 f + o is face f with orientation o. Across an interior edge, two faces traversing it in
    opposite directions keep the same orientation bit, otherwise they swap it. The mesh is
    orientable iff no face meets its own flipped copy.
    """
    interior = count[eid] == 2
    h = np.flatnonzero(interior)
    order = np.argsort(eid[h], kind="stable")
    h = h[order]
    ha, hb = h[0::2], h[1::2]
    fa, fb = ha // 3, hb // 3
    swap = (forward[ha] == forward[hb]).astype(np.int64)
    rows = np.r_[2 * fa, 2 * fa + 1]
    cols = np.r_[2 * fb + swap, 2 * fb + 1 - swap]
    _, label = _components(2 * k, rows, cols)
    return bool(np.all(label[0::2] != label[1::2]))
