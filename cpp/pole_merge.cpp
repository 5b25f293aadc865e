// Greedy cover in order of decreasing radius: a ball is kept unless a kept ball of a neighbouring
// merge-radius class (delta in the same or an adjacent power-of-two range) lies within its merge
// radius, found through hash grids of cell side >= delta.
#include "pole_merge.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace crustmesh {

namespace {

using Vec3 = std::array<double, 3>;

double squared_distance(const Vec3& a, const Vec3& b) {
  const double x = a[0] - b[0], y = a[1] - b[1], z = a[2] - b[2];
  return x * x + y * y + z * z;
}

}  // namespace

std::vector<std::int64_t> merge_poles(const std::vector<Vec3>& centre,
                                      const std::vector<double>& d2,
                                      const std::vector<double>& delta) {
  const std::size_t m = d2.size();
  std::vector<std::int64_t> keeper(m);
  for (std::size_t i = 0; i < m; ++i) keeper[i] = static_cast<std::int64_t>(i);
  struct Key {
    int level;
    std::int64_t x, y, z;
    bool operator==(const Key& o) const {
      return level == o.level && x == o.x && y == o.y && z == o.z;
    }
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const {
      std::uint64_t h = static_cast<std::uint64_t>(k.level) * 0x9E3779B97F4A7C15ull;
      for (std::int64_t v : {k.x, k.y, k.z}) {
        h ^= static_cast<std::uint64_t>(v) + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
      }
      return static_cast<std::size_t>(h);
    }
  };
  std::vector<std::int64_t> order(m);
  for (std::size_t i = 0; i < m; ++i) order[i] = static_cast<std::int64_t>(i);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::int64_t a, std::int64_t b) { return d2[a] > d2[b]; });
  struct Link {
    std::int64_t ball, next;
  };
  std::unordered_map<Key, std::int64_t, KeyHash> head;  // kept balls of a cell: a linked list
  std::vector<Link> link;
  constexpr double kLimit = 4.0e18;
  for (const std::int64_t i : order) {
    if (!(delta[i] > 0.0) || !std::isfinite(delta[i])) continue;
    int level = 0;
    std::frexp(delta[i], &level);  // delta in [2^(level-1), 2^level)
    bool representable = true;
    for (int k = 0; k < 3; ++k) {
      representable = representable && std::abs(centre[i][k]) < kLimit * std::ldexp(1.0, level);
    }
    if (!representable) continue;
    const double reach2 = delta[i] * delta[i];
    // Grid `level` holds the kept balls of classes level - 1 and level, grid level + 1 those of
    // level and level + 1; both have cells at least as wide as delta[i].
    bool merged = false;
    for (int grid = level; grid <= level + 1 && !merged; ++grid) {
      const double side = std::ldexp(1.0, grid);
      std::int64_t cell[3];
      for (int k = 0; k < 3; ++k) {
        cell[k] = static_cast<std::int64_t>(std::floor(centre[i][k] / side));
      }
      for (int dx = -1; dx <= 1 && !merged; ++dx) {
        for (int dy = -1; dy <= 1 && !merged; ++dy) {
          for (int dz = -1; dz <= 1 && !merged; ++dz) {
            const auto found = head.find(Key{grid, cell[0] + dx, cell[1] + dy, cell[2] + dz});
            if (found == head.end()) continue;
            for (std::int64_t e = found->second; e >= 0; e = link[e].next) {
              const std::int64_t k = link[e].ball;
              if (squared_distance(centre[k], centre[i]) <= reach2) {
                keeper[i] = k;
                merged = true;
                break;
              }
            }
          }
        }
      }
    }
    if (merged) continue;
    for (int grid = level; grid <= level + 1; ++grid) {
      const double side = std::ldexp(1.0, grid);
      Key key{grid, 0, 0, 0};
      key.x = static_cast<std::int64_t>(std::floor(centre[i][0] / side));
      key.y = static_cast<std::int64_t>(std::floor(centre[i][1] / side));
      key.z = static_cast<std::int64_t>(std::floor(centre[i][2] / side));
      const std::int64_t e = static_cast<std::int64_t>(link.size());
      auto [slot, inserted] = head.try_emplace(key, e);
      link.push_back(Link{i, inserted ? -1 : slot->second});
      if (!inserted) slot->second = e;
    }
  }
  return keeper;
}

}  // namespace crustmesh
