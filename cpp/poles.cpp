#include "poles.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <iterator>

#include "interrupt.hpp"
#include "parallel.hpp"

namespace crustmesh {

namespace {

// The unit outer normal of the hull facet of infinite cell c, and its three vertex infos in
// increasing order (the normal is computed in that order, so that its rounding does not depend
// on how CGAL stores the cell).
bool hull_facet(const Delaunay& dt, const Delaunay::Cell_handle& c, Vec3& normal,
                std::int64_t (&ids)[3]) {
  const int inf = c->index(dt.infinite_vertex());
  int corner[3];
  for (int k = 0, m = 0; k < 4; ++k) {
    if (k != inf) corner[m++] = k;
  }
  std::sort(corner, corner + 3,
            [&](int a, int b) { return c->vertex(a)->info() < c->vertex(b)->info(); });
  Vec3 p[3];
  for (int m = 0; m < 3; ++m) {
    p[m] = xyz_of(c->vertex(corner[m])->point());
    ids[m] = c->vertex(corner[m])->info();
  }
  Vec3 n = cross(sub(p[1], p[0]), sub(p[2], p[0]));
  const double len = norm(n);
  if (!(len > 0.0)) return false;
  // Outward: away from the finite cell on the other side.
  const auto inside = c->neighbor(inf);
  const Vec3 o = xyz_of(inside->vertex(inside->index(c))->point());
  if (dot(n, sub(o, p[0])) > 0.0) n = scaled(n, -1.0);
  normal = scaled(n, 1.0 / len);
  return true;
}

// The passes below keep a running best per sample in each of up to kMaxLanes threads ("lanes")
// and merge the lanes afterwards. Their bests are maxima of a total order, so the result is the
// same whichever lane saw which cell.
constexpr std::size_t kMaxLanes = 4;

std::size_t lane_count(std::size_t n_cells) {
  constexpr std::size_t kMinCellsPerLane = 1u << 16;
  return std::max<std::size_t>(
      1, std::min({worker_threads(), kMaxLanes, n_cells / kMinCellsPerLane}));
}

// Calls body(lane, cell, s, centre, d) for every incidence of a usable Voronoi vertex (the
// centre of `cell`) and a sample s of its cell, with d = centre - s; blocks of cells are run in
// cell order, each by one of `lanes` threads. Returns the number of cells whose centre is not
// usable.
template <class Body>
std::size_t for_each_incidence(const SampleTriangulation& st, const VoronoiVertices& voronoi,
                               std::size_t lanes, const Body& body) {
  const auto ns = static_cast<std::int64_t>(st.n_samples());
  constexpr std::size_t kBlock = 1u << 13;
  const bool stored = !voronoi.stored_usable.empty();
  std::vector<Vec3> block_centre(stored ? 0 : lanes * kBlock);
  std::vector<std::uint8_t> block_usable(stored ? 0 : lanes * kBlock);
  std::vector<std::size_t> n_unusable(lanes, 0);
  for_each_chunk_in_slots(st.n_cells(), kBlock, lanes, [&](std::size_t lane, std::size_t begin,
                                                           std::size_t end) {
    Vec3* own_centre = stored ? nullptr : block_centre.data() + lane * kBlock;
    std::uint8_t* own_usable = stored ? nullptr : block_usable.data() + lane * kBlock;
    for (std::size_t id = begin; !stored && id < end; ++id) {
      if (id + 16 < end) prefetch_cell(voronoi.cell[id + 16]);
      if (id + 8 < end) prefetch_vertices(voronoi.cell[id + 8]);
      own_usable[id - begin] = voronoi.centre_of(id, own_centre[id - begin]) ? 1 : 0;
    }
    const Vec3* centre = stored ? voronoi.stored_centre.data() + begin : own_centre;
    const std::uint8_t* usable = stored ? voronoi.stored_usable.data() + begin : own_usable;
    for (std::size_t id = begin; id < end; ++id) {
      if (id + 16 < end) prefetch_cell(voronoi.cell[id + 16]);
      if (id + 8 < end) prefetch_vertices(voronoi.cell[id + 8]);
      if (!usable[id - begin]) {
        ++n_unusable[lane];
        continue;
      }
      const auto& c = voronoi.cell[id];
      const Vec3& at = centre[id - begin];
      for (int k = 0; k < 4; ++k) {
        const auto v = c->vertex(k);
        const std::int64_t s = v->info();
        if (s < ns) body(lane, c, s, at, sub(at, xyz_of(v->point())));
      }
    }
  });
  std::size_t total = 0;
  for (const std::size_t count : n_unusable) total += count;
  return total;
}

// A sample's farthest Voronoi vertex so far in one lane.
struct Farthest {
  double d2 = -1.0;
  Delaunay::Cell_handle cell;
  Vec3 centre{0.0, 0.0, 0.0};
};

// Whether a vertex at squared distance d2, the centre of cell c, beats the best so far: farther,
// or as far and of smaller sorted vertex infos.
bool farther(double d2, const Delaunay::Cell_handle& c, double best_d2,
             const Delaunay::Cell_handle& best) {
  return d2 > best_d2 ||
         (d2 == best_d2 && best != Delaunay::Cell_handle() && cell_key(c) < cell_key(best));
}

// Per sample, the farthest usable Voronoi vertex among the incidences `accept(s, d)` takes,
// starting from (d2, centre, cell); the lanes beyond the first keep their own bests, merged in.
template <class Accept>
std::size_t farthest_vertices(const SampleTriangulation& st, const VoronoiVertices& voronoi,
                              std::vector<double>& d2, std::vector<Vec3>& centre,
                              std::vector<Delaunay::Cell_handle>& cell, const Accept& accept) {
  const std::size_t n = st.n_samples();
  const std::size_t lanes = lane_count(st.n_cells());
  std::vector<std::vector<Farthest>> more(lanes - 1, std::vector<Farthest>(n));
  const std::size_t n_unusable = for_each_incidence(
      st, voronoi, lanes,
      [&](std::size_t lane, const Delaunay::Cell_handle& c, std::int64_t s, const Vec3& at,
          const Vec3& d) {
        if (!accept(s, d)) return;
        const double dist2 = dot(d, d);
        if (lane == 0) {
          if (farther(dist2, c, d2[s], cell[s])) {
            d2[s] = dist2;
            centre[s] = at;
            cell[s] = c;
          }
          return;
        }
        Farthest& best = more[lane - 1][s];
        if (farther(dist2, c, best.d2, best.cell)) best = {dist2, c, at};
      });
  for (const auto& lane : more) {
    for_each_chunk(n, 1u << 16, [&](std::size_t, std::size_t begin, std::size_t end) {
      for (std::size_t s = begin; s < end; ++s) {
        const Farthest& best = lane[s];
        if (best.cell != Delaunay::Cell_handle() && farther(best.d2, best.cell, d2[s], cell[s])) {
          d2[s] = best.d2;
          centre[s] = best.centre;
          cell[s] = best.cell;
        }
      }
    });
  }
  return n_unusable;
}

}  // namespace

VoronoiVertices voronoi_vertices(const SampleTriangulation& st, const PoleOptions& options,
                                 bool store) {
  const Delaunay& dt = st.dt();
  VoronoiVertices out;
  out.options = options;
  out.cell.reserve(st.n_cells());
  for (auto c = dt.finite_cells_begin(); c != dt.finite_cells_end(); ++c) out.cell.push_back(c);
  if (store) {
    std::vector<Vec3> centre(st.n_cells());
    std::vector<std::uint8_t> usable(st.n_cells());
    out.centres(0, st.n_cells(), centre.data(), usable.data());
    out.stored_centre = std::move(centre);
    out.stored_usable = std::move(usable);
  }
  return out;
}

bool VoronoiVertices::centre_of(std::size_t id, Vec3& out) const {
  if (!stored_usable.empty()) {
    out = stored_centre[id];
    return stored_usable[id] != 0;
  }
  if (!cell_centre(canonical_cell(cell[id]), out)) return false;
  if (!std::isfinite(options.far_limit)) return true;
  const Vec3 off = sub(out, options.middle);
  return dot(off, off) <= options.far_limit * options.far_limit;
}

void VoronoiVertices::centres(std::size_t begin, std::size_t end, Vec3* centre,
                              std::uint8_t* usable) const {
  for_each_chunk(end - begin, 1u << 10, [&](std::size_t, std::size_t first, std::size_t last) {
    for (std::size_t k = first; k < last; ++k) {
      if (k + 16 < last) prefetch_cell(cell[begin + k + 16]);
      if (k + 8 < last) prefetch_vertices(cell[begin + k + 8]);
      usable[k] = centre_of(begin + k, centre[k]) ? 1 : 0;
    }
  });
}

SamplePoles compute_poles(const SampleTriangulation& st, const VoronoiVertices& voronoi,
                          bool second) {
  const Delaunay& dt = st.dt();
  const std::size_t n = st.n_samples();
  const auto ns = static_cast<std::int64_t>(n);
  SamplePoles out;
  out.first_cell.assign(n, -1);
  out.second_cell.assign(n, -1);
  out.first.assign(n, Vec3{0.0, 0.0, 0.0});
  out.second.assign(n, Vec3{0.0, 0.0, 0.0});
  out.first_d2.assign(n, -1.0);
  out.second_d2.assign(n, -1.0);
  out.vector.assign(n, Vec3{0.0, 0.0, 0.0});
  out.on_hull.assign(n, 0);
  std::vector<Delaunay::Cell_handle> first_of(n), second_of(n);

  // Hull samples: the sum of the unit outer normals around them; p+ at infinity.
  // The normals are summed in the order of the facets' sorted vertex infos, so that the sums
  // round alike however the triangulation was built.
  std::vector<Delaunay::Cell_handle> infinite;
  dt.incident_cells(dt.infinite_vertex(), std::back_inserter(infinite));
  struct HullFacet {
    std::array<std::int64_t, 3> ids;
    Vec3 normal;
  };
  std::vector<HullFacet> facets;
  facets.reserve(infinite.size());
  for (const auto& c : infinite) {
    HullFacet f;
    std::int64_t ids[3];
    if (!hull_facet(dt, c, f.normal, ids)) continue;
    f.ids = {ids[0], ids[1], ids[2]};
    facets.push_back(f);
  }
  std::sort(facets.begin(), facets.end(),
            [](const HullFacet& a, const HullFacet& b) { return a.ids < b.ids; });
  for (const HullFacet& f : facets) {
    const Vec3& normal = f.normal;
    for (const std::int64_t s : f.ids) {
      if (s >= ns) continue;
      out.on_hull[s] = 1;
      out.vector[s] = add(out.vector[s], normal);
    }
  }
  for (std::size_t s = 0; s < n; ++s) {
    if (out.on_hull[s]) out.first_d2[s] = std::numeric_limits<double>::infinity();
  }

  // p+: the farthest Voronoi vertex of each bounded cell.
  out.n_unusable_centres =
      farthest_vertices(st, voronoi, out.first_d2, out.first, first_of,
                        [&](std::int64_t s, const Vec3&) { return !out.on_hull[s]; });
  // Unit pole vectors: toward p+, or the normalised normal sum on the hull.
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v) {
    const std::int64_t s = v->info();
    if (s >= ns) continue;
    if (out.on_hull[s]) {
      const double len = norm(out.vector[s]);
      out.vector[s] = len > 0.0 ? scaled(out.vector[s], 1.0 / len) : Vec3{0.0, 0.0, 0.0};
    } else if (first_of[s] != Delaunay::Cell_handle()) {
      out.first_cell[s] = first_of[s]->info();
      const Vec3 d = sub(out.first[s], xyz_of(v->point()));
      const double len = norm(d);
      out.vector[s] = len > 0.0 ? scaled(d, 1.0 / len) : Vec3{0.0, 0.0, 0.0};
    }
  }
  if (!second) return out;
  // p-: the farthest Voronoi vertex on the other side of the pole vector (cos <= 0).
  farthest_vertices(st, voronoi, out.second_d2, out.second, second_of,
                    [&](std::int64_t s, const Vec3& d) {
                      return !(out.vector[s] == Vec3{0.0, 0.0, 0.0}) &&
                             !(dot(d, out.vector[s]) > 0.0);
                    });
  for (std::size_t s = 0; s < n; ++s) {
    if (second_of[s] != Delaunay::Cell_handle()) out.second_cell[s] = second_of[s]->info();
  }
  return out;
}

std::vector<double> lfs_lower_bounds(const SampleTriangulation& st,
                                     const VoronoiVertices& voronoi, const SamplePoles& poles,
                                     double r) {
  const std::size_t n = st.n_samples();
  std::vector<double> bound(n, 0.0);
  if (!(r < 1.0)) return bound;
  const double band = std::cos(2.0 * r);
  const std::size_t lanes = lane_count(st.n_cells());
  std::vector<std::vector<double>> more(lanes - 1, std::vector<double>(n, 0.0));
  for_each_incidence(st, voronoi, lanes,
                     [&](std::size_t lane, const Delaunay::Cell_handle&, std::int64_t s,
                         const Vec3&, const Vec3& d) {
                       const double d2 = dot(d, d);
                       if (!(d2 > 0.0)) return;
                       const double dist = std::sqrt(d2);
                       const double cos_phi = dot(d, poles.vector[s]) / dist;
                       if (!(cos_phi > -band && cos_phi < band)) return;
                       const double value =
                           dist / r * (std::sqrt(std::max(0.0, 1.0 - cos_phi * cos_phi)) - r);
                       double& best = lane == 0 ? bound[s] : more[lane - 1][s];
                       if (value > best) best = value;
                     });
  for (const auto& lane : more) {
    for (std::size_t s = 0; s < n; ++s) bound[s] = std::max(bound[s], lane[s]);
  }
  return bound;
}

}  // namespace crustmesh
