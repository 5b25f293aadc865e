// Each sample's complement of the cocone is two convex cones with apex s (half-angle
// pi/2 - theta around +v and -v). A segment misses the cocone exactly when both endpoints lie in
// the same cone; a ray from a point in a cone stays in it exactly when its direction does too.
#include "cocone.hpp"

#include <cmath>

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
      if (id + 8 < end) prefetch_vertices(voronoi.cell[id + 8]);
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

}  // namespace

std::vector<std::int64_t> cocone_candidates(const SampleTriangulation& st,
                                            const VoronoiVertices& voronoi,
                                            const SamplePoles& poles, double theta) {
  const Delaunay& dt = st.dt();
  const auto ns = static_cast<std::int64_t>(st.n_samples());
  const double sin_theta = std::sin(theta);
  const std::vector<std::uint8_t> code = side_codes(st, voronoi, poles, sin_theta);
  // Facets of the cells [begin, end), each facet once (from the cell of smaller id).
  const auto facets_of = [&](std::size_t begin, std::size_t end, std::vector<std::int64_t>& out) {
    for (std::size_t id = begin; id < end; ++id) {
      // Memory latency, not arithmetic, bounds this loop: ask for the neighbour cells 16 cells
      // ahead and for their side codes 8 cells ahead (their ids are in cache by then).
      if (id + 16 < end) {
        const auto& ahead = voronoi.cell[id + 16];
        for (int i = 0; i < 4; ++i) __builtin_prefetch(&*ahead->neighbor(i));
      }
      if (id + 8 < end) {
        const auto& ahead = voronoi.cell[id + 8];
        for (int i = 0; i < 4; ++i) {
          const std::int64_t other = ahead->neighbor(i)->info();
          if (other >= 0) __builtin_prefetch(&code[other]);
        }
      }
      const std::uint8_t here = code[id];
      const auto& c = voronoi.cell[id];
      for (int i = 0; i < 4; ++i) {
        const auto other = c->neighbor(i);
        const bool hull = dt.is_infinite(other);
        if (!hull && other->info() < static_cast<std::int64_t>(id)) continue;
        std::int64_t ids[3];
        int slot[3];
        bool samples = true;
        for (int j = 0, m = 0; j < 4; ++j) {
          if (j == i) continue;
          slot[m] = j;
          ids[m++] = c->vertex(j)->info();
          samples = samples && c->vertex(j)->info() < ns;
        }
        if (!samples) continue;
        bool candidate = true;
        if (here != kUnknown && hull) {
          // The dual ray runs along the outer normal: away from the vertex opposite the facet.
          Vec3 p[3];
          for (int m = 0; m < 3; ++m) p[m] = xyz_of(c->vertex(slot[m])->point());
          Vec3 n = cross(sub(p[1], p[0]), sub(p[2], p[0]));
          if (dot(n, sub(xyz_of(c->vertex(i)->point()), p[0])) > 0.0) n = scaled(n, -1.0);
          if (norm(n) > 0.0) {
            for (int m = 0; m < 3 && candidate; ++m) {
              const int a = side_at(here, slot[m]);
              candidate = !(a != 0 && a == cone_side(n, poles.vector[ids[m]], sin_theta));
            }
          }
        } else if (here != kUnknown && code[other->info()] != kUnknown) {
          const std::uint8_t there = code[other->info()];
          for (int m = 0; m < 3 && candidate; ++m) {
            const int a = side_at(here, slot[m]);
            candidate = !(a != 0 && a == side_at(there, other->index(c->vertex(slot[m]))));
          }
        }
        if (candidate) out.insert(out.end(), ids, ids + 3);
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
