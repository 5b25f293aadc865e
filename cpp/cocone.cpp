// Each sample's complement of the cocone is two convex cones with apex s (half-angle
// pi/2 - theta around +v and -v). A segment misses the cocone exactly when both endpoints lie in
// the same cone; a ray from a point in a cone stays in it exactly when its direction does too.
#include "cocone.hpp"

#include <cmath>
#include <stdexcept>

#include "parallel.hpp"

namespace crustmesh {

namespace {

// +1 / -1: x - s lies in the cone around +v / -v; 0: in the cocone (or s itself).
inline int cone_side(const Vec3& offset, const Vec3& v, double sin_theta) {
  const double len = norm(offset);
  if (!(len > 0.0)) return 0;
  const double c = dot(offset, v) / len;
  return c > sin_theta ? 1 : (c < -sin_theta ? -1 : 0);
}

// A cell's side code: two bits per vertex slot k (CGAL's local index), the cone its
// circumcentre lies in as seen from vertex k: 0 the cocone, 1 the cone around +v, 2 around -v.
// kUnknown: the cell has no usable circumcentre (inside every cocone).
constexpr std::uint8_t kUnknown = 0xFF;
inline int side_at(std::uint8_t code, int k) {
  const int bits = (code >> (2 * k)) & 3;
  return bits == 1 ? 1 : (bits == 2 ? -1 : 0);
}

// The side codes of every finite cell, by cell id: one byte a cell, where the circumcentres
// themselves would take 24.
std::vector<std::uint8_t> side_codes(const SampleTriangulation& st, const VoronoiVertices& voronoi,
                                     const SamplePoles& poles, double sin_theta) {
  const auto ns = static_cast<std::int64_t>(st.n_samples());
  std::vector<std::uint8_t> code(st.n_cells());
  for_each_chunk(st.n_cells(), 1u << 14, [&](std::size_t, std::size_t begin, std::size_t end) {
    for (std::size_t id = begin; id < end; ++id) {
      if (id + 16 < end) prefetch_cell(voronoi.cell[id + 16]);
      if (id + 8 < end) prefetch_vertices(voronoi.cell[id + 8]);
      if (id + 4 < end) {  // the vertices' records are in cache: ask for their pole vectors
        const auto& ahead = voronoi.cell[id + 4];
        for (int k = 0; k < 4; ++k) {
          const std::int64_t info = ahead->vertex(k)->info();
          if (info < ns) __builtin_prefetch(&poles.vector[info]);
        }
      }
      Vec3 centre;
      if (!voronoi.centre_of(id, centre)) {
        code[id] = kUnknown;
        continue;
      }
      const auto& c = voronoi.cell[id];
      std::uint8_t bits = 0;
      for (int k = 0; k < 4; ++k) {
        const auto v = c->vertex(k);
        if (v->info() >= ns) continue;
        const int side = cone_side(sub(centre, xyz_of(v->point())), poles.vector[v->info()],
                                   sin_theta);
        bits |= static_cast<std::uint8_t>((side == 1 ? 1 : (side == -1 ? 2 : 0)) << (2 * k));
      }
      code[id] = bits;
    }
  });
  return code;
}

// Whether the dual Voronoi edge of facet i of finite cell c (side code `here`) meets the cocones
// of the facet's three vertices. Reads only side codes, cell records and, for a hull facet, the
// facet's points: a vertex that is not a sample has side 0 and never vetoes.
bool dual_edge_meets_cocones(const Delaunay::Cell_handle& c, int i, std::uint8_t here,
                             const std::vector<std::uint8_t>& code, const SamplePoles& poles,
                             double sin_theta) {
  if (here == kUnknown) return true;
  const auto other = c->neighbor(i);
  if (other->info() < 0) {
    // The dual ray runs along the outer normal: away from the vertex opposite the facet.
    int slot[3];
    for (int j = 0, m = 0; j < 4; ++j) {
      if (j != i) slot[m++] = j;
    }
    Vec3 p[3];
    for (int m = 0; m < 3; ++m) p[m] = xyz_of(c->vertex(slot[m])->point());
    Vec3 n = cross(sub(p[1], p[0]), sub(p[2], p[0]));
    if (dot(n, sub(xyz_of(c->vertex(i)->point()), p[0])) > 0.0) n = scaled(n, -1.0);
    if (!(norm(n) > 0.0)) return true;
    for (int m = 0; m < 3; ++m) {
      const int a = side_at(here, slot[m]);
      if (a != 0 && a == cone_side(n, poles.vector[c->vertex(slot[m])->info()], sin_theta)) {
        return false;
      }
    }
    return true;
  }
  const std::uint8_t there = code[other->info()];
  if (there == kUnknown) return true;
  for (int j = 0; j < 4; ++j) {
    if (j == i) continue;
    const int a = side_at(here, j);
    if (a != 0 && a == side_at(there, other->index(c->vertex(j)))) return false;
  }
  return true;
}

}  // namespace

std::vector<std::int64_t> cocone_candidates(const SampleTriangulation& st,
                                            const VoronoiVertices& voronoi,
                                            const SamplePoles& poles, double theta) {
  if (st.released() || voronoi.cell.size() != st.n_cells() ||
      poles.vector.size() != st.n_samples()) {
    throw std::invalid_argument("cocone_candidates needs the triangulation, its Voronoi vertices "
                                "and its poles, all of the same triangulation");
  }
  const auto ns = static_cast<std::int64_t>(st.n_samples());
  const double sin_theta = std::sin(theta);
  const std::vector<std::uint8_t> code = side_codes(st, voronoi, poles, sin_theta);
  // Facets of the cells [begin, end), each facet once (from the cell of smaller id; infinite
  // cells have id -1). The vertices are read only for the candidates.
  const auto facets_of = [&](std::size_t begin, std::size_t end, std::vector<std::int64_t>& out) {
    for (std::size_t id = begin; id < end; ++id) {
      // Memory latency, not arithmetic, bounds this loop: ask for the cell records 32 cells
      // ahead, for their neighbours' 16 ahead and for those's side codes 8 ahead (by then each
      // address is in cache).
      if (id + 32 < end) prefetch_cell(voronoi.cell[id + 32]);
      if (id + 16 < end) {
        const auto& ahead = voronoi.cell[id + 16];
        for (int i = 0; i < 4; ++i) prefetch_cell(ahead->neighbor(i));
      }
      if (id + 8 < end) {
        const auto& ahead = voronoi.cell[id + 8];
        for (int i = 0; i < 4; ++i) {
          const std::int64_t other = ahead->neighbor(i)->info();
          if (other >= 0) __builtin_prefetch(&code[other]);
        }
      }
      const auto& c = voronoi.cell[id];
      for (int i = 0; i < 4; ++i) {
        const std::int64_t other = c->neighbor(i)->info();
        if (other >= 0 && other < static_cast<std::int64_t>(id)) continue;
        if (!dual_edge_meets_cocones(c, i, code[id], code, poles, sin_theta)) continue;
        std::int64_t ids[3];
        bool samples = true;
        for (int j = 0, m = 0; j < 4; ++j) {
          if (j == i) continue;
          ids[m] = c->vertex(j)->info();
          samples = samples && ids[m++] < ns;
        }
        if (samples) out.insert(out.end(), ids, ids + 3);
      }
    }
  };
  constexpr std::size_t kChunk = 1u << 14;
  std::vector<std::vector<std::int64_t>> parts((st.n_cells() + kChunk - 1) / kChunk);
  for_each_chunk(st.n_cells(), kChunk, [&](std::size_t k, std::size_t begin, std::size_t end) {
    facets_of(begin, end, parts[k]);
  });
  std::size_t total = 0;
  for (const auto& part : parts) total += part.size();
  std::vector<std::int64_t> out;
  out.reserve(total);
  for (auto& part : parts) {
    out.insert(out.end(), part.begin(), part.end());
    std::vector<std::int64_t>().swap(part);
  }
  return out;
}

}  // namespace crustmesh
