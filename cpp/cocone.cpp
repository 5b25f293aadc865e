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

struct Endpoint {
  bool known = false;  // false: no circumcentre, inside every cocone
  bool at_infinity = false;
  Vec3 point{};        // the circumcentre, or the ray's direction when at infinity
};

}  // namespace

std::vector<std::int64_t> cocone_candidates(const SampleTriangulation& st,
                                            const VoronoiVertices& voronoi,
                                            const SamplePoles& poles, double theta) {
  const Delaunay& dt = st.dt();
  const auto ns = static_cast<std::int64_t>(st.n_samples());
  const double sin_theta = std::sin(theta);
  const auto centre_of = [&](const Delaunay::Cell_handle& c) {
    Endpoint e;
    e.known = voronoi.usable[c->info()] != 0;
    e.point = voronoi.centre[c->info()];
    return e;
  };
  // Facets of the cells [begin, end), each facet once (from the cell of smaller id).
  const auto facets_of = [&](std::size_t begin, std::size_t end, std::vector<std::int64_t>& out) {
    for (std::size_t id = begin; id < end; ++id) {
      // Memory latency, not arithmetic, bounds this loop: ask for the neighbour cells 16 cells
      // ahead and for their Voronoi vertices 8 cells ahead (their ids are in cache by then).
      if (id + 16 < end) {
        const auto& ahead = voronoi.cell[id + 16];
        for (int i = 0; i < 4; ++i) __builtin_prefetch(&*ahead->neighbor(i));
      }
      if (id + 8 < end) {
        const auto& ahead = voronoi.cell[id + 8];
        for (int i = 0; i < 4; ++i) {
          const std::int64_t other = ahead->neighbor(i)->info();
          if (other >= 0) {
            __builtin_prefetch(&voronoi.centre[other]);
            __builtin_prefetch(&voronoi.usable[other]);
          }
        }
      }
      const auto& c = voronoi.cell[id];
      const Endpoint here = centre_of(c);
      for (int i = 0; i < 4; ++i) {
        const auto other = c->neighbor(i);
        const bool hull = dt.is_infinite(other);
        if (!hull && other->info() < static_cast<std::int64_t>(id)) continue;
        std::int64_t ids[3];
        Vec3 p[3];
        bool samples = true;
        for (int j = 0, m = 0; j < 4; ++j) {
          if (j == i) continue;
          const auto v = c->vertex(j);
          ids[m] = v->info();
          p[m++] = xyz_of(v->point());
          samples = samples && v->info() < ns;
        }
        if (!samples) continue;
        Endpoint there;
        if (hull) {
          // Outer normal: away from the cell's vertex opposite the facet.
          Vec3 n = cross(sub(p[1], p[0]), sub(p[2], p[0]));
          if (dot(n, sub(xyz_of(c->vertex(i)->point()), p[0])) > 0.0) n = scaled(n, -1.0);
          there.known = norm(n) > 0.0;
          there.at_infinity = true;
          there.point = n;
        } else {
          there = centre_of(other);
        }
        bool candidate = true;
        for (int m = 0; m < 3 && candidate; ++m) {
          if (!here.known || !there.known) break;  // an unknown endpoint: inside every cocone
          const Vec3& v = poles.vector[ids[m]];
          const int a = cone_side(sub(here.point, p[m]), v, sin_theta);
          const int b = there.at_infinity ? cone_side(there.point, v, sin_theta)
                                          : cone_side(sub(there.point, p[m]), v, sin_theta);
          candidate = !(a != 0 && a == b);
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
