#include "edge_table.hpp"

#include <algorithm>
#include <utility>

#include "interrupt.hpp"

namespace crustmesh {

namespace {

inline std::int64_t tail_of(const std::int64_t* faces, std::int64_t h) {
  return faces[h];  // faces is row-major (K, 3): half-edge h starts at corner h
}

inline std::int64_t head_of(const std::int64_t* faces, std::int64_t h) {
  return faces[3 * (h / 3) + (h % 3 + 1) % 3];
}

// Faces whose vertex set repeats an earlier face's. A copy of a face shares its three edges, so a
// face whose edges are each in two faces repeats another iff its three twins lie in one face, a
// face with an edge in one face repeats none, and the rest (next to a non-manifold edge) are
// keyed by their smallest edge and the vertex opposite it, and sorted.
std::int64_t count_duplicate_faces(const std::int64_t* faces, std::size_t n_faces,
                                   const EdgeTable& table) {
  std::int64_t n_duplicate = 0;
  std::vector<std::pair<std::int64_t, std::int64_t>> keyed;
  for (std::int64_t f = 0; f < static_cast<std::int64_t>(n_faces); ++f) {
    const std::int64_t* t = &table.twin[3 * f];
    const std::int64_t* e = &table.edge_of_half[3 * f];
    if (t[0] >= 0 && t[1] >= 0 && t[2] >= 0) {
      const std::int64_t g = t[0] / 3;
      n_duplicate += g > f && t[1] / 3 == g && t[2] / 3 == g;
    } else if (table.count[e[0]] > 2 || table.count[e[1]] > 2 || table.count[e[2]] > 2) {
      if (table.count[e[0]] == 1 || table.count[e[1]] == 1 || table.count[e[2]] == 1) continue;
      const int j = e[0] < e[1] ? (e[0] < e[2] ? 0 : 2) : (e[1] < e[2] ? 1 : 2);
      keyed.emplace_back(e[j], faces[3 * f + (j + 2) % 3]);
    }
  }
  std::sort(keyed.begin(), keyed.end());
  for (std::size_t i = 1; i < keyed.size(); ++i) n_duplicate += keyed[i] == keyed[i - 1];
  return n_duplicate;
}

}  // namespace

EdgeTable edge_table(const std::int64_t* faces, std::size_t n_faces, std::size_t n) {
  const std::int64_t n_half = static_cast<std::int64_t>(3 * n_faces);
  // Bucket the half-edges by their smaller endpoint (a counting sort, each entry carrying the
  // larger endpoint so that no face is read out of order again), then sort each bucket by
  // (larger endpoint, half-edge): the edges come out in the order of the key lo * n + hi. An
  // entry holds 2 h + 1 for a half-edge h that runs lo -> hi, 2 h for hi -> lo.
  std::vector<std::int64_t> start(n + 1, 0);
  for (std::int64_t h = 0; h < n_half; ++h) {
    ++start[std::min(tail_of(faces, h), head_of(faces, h)) + 1];
  }
  for (std::size_t v = 0; v < n; ++v) start[v + 1] += start[v];
  std::vector<std::pair<std::int64_t, std::int64_t>> bucket(n_half);
  {
    std::vector<std::int64_t> fill(start.begin(), start.end() - 1);
    for (std::int64_t h = 0; h < n_half; ++h) {
      const std::int64_t a = tail_of(faces, h), b = head_of(faces, h);
      bucket[fill[std::min(a, b)]++] = {std::max(a, b), 2 * h + (a < b)};
    }
  }
  EdgeTable table;
  table.edge_of_half.resize(n_half);
  table.twin.assign(n_half, -1);
  table.edges.reserve(n_half + 2);  // a closed mesh has 3K / 2 edges
  table.count.reserve(n_half / 2 + 1);
  table.first_half.reserve(n_half / 2 + 1);
  InterruptPoller poller;
  for (std::size_t v = 0; v < n; ++v) {
    const auto begin = bucket.begin() + start[v], end = bucket.begin() + start[v + 1];
    std::sort(begin, end);
    for (auto it = begin; it != end; ++it) {
      const auto [hi, code] = *it;
      const std::int64_t h = code >> 1;
      if (it == begin || (it - 1)->first != hi) {
        table.edges.push_back(static_cast<std::int64_t>(v));
        table.edges.push_back(hi);
        table.count.push_back(0);
        table.first_half.push_back(h);
      }
      const std::size_t e = table.count.size() - 1;
      table.edge_of_half[h] = static_cast<std::int64_t>(e);
      ++table.count[e];
      // The second half of an edge follows its first in the sorted bucket.
      if (table.count[e] == 2 && (it + 1 == end || (it + 1)->first != hi)) {
        const std::int64_t other_code = (it - 1)->second;
        table.twin[h] = other_code >> 1;
        table.twin[other_code >> 1] = h;
        table.n_misoriented += (code & 1) == (other_code & 1);
      }
    }
    poller.tick();
  }
  table.n_duplicate_faces = count_duplicate_faces(faces, n_faces, table);
  return table;
}

std::vector<std::int64_t> oriented_fans(const std::int64_t* faces, std::size_t n_faces,
                                        const std::int64_t* twin, std::size_t n) {
  const std::int64_t n_half = static_cast<std::int64_t>(3 * n_faces);
  // Corner c sits at faces[c] and owns the outgoing half-edge c; rotating about its vertex it
  // moves to the corner of the face across that half-edge, at the same vertex, and back across
  // its incoming half-edge. A walk from a corner goes forward until it closes or meets the
  // boundary, then backward from its first corner: it visits that corner's whole fan. The
  // corners are taken in order and an unvisited one starts a walk unless its vertex has had one;
  // such a corner left unvisited once every walk is over lies in a second fan of its vertex.
  std::vector<bool> visited(n_half, false), walked(n, false);
  std::vector<std::int64_t> second;  // corners of vertices with a walk, unvisited when met
  // Each walk chases twin[] through memory, one miss a step: kLanes walks advance in turn, so
  // that their misses overlap instead of following each other.
  constexpr int kLanes = 16;
  struct Walk {
    std::int64_t first, c;
    bool backward;
  };
  Walk lane[kLanes];
  int n_active = 0;
  std::int64_t next_corner = 0;
  std::vector<std::int64_t> fans(n, 0);
  const auto start_walks = [&] {
    for (; n_active < kLanes && next_corner < n_half; ++next_corner) {
      const std::int64_t c = next_corner, v = faces[c];
      if (visited[c]) continue;
      if (walked[v]) {
        second.push_back(c);
        continue;
      }
      walked[v] = true;
      fans[v] = 1;
      visited[c] = true;
      lane[n_active++] = {c, c, false};
      __builtin_prefetch(&twin[c]);
    }
  };
  InterruptPoller poller;
  start_walks();
  while (n_active > 0) {
    for (int i = 0; i < n_active;) {
      Walk& w = lane[i];
      // Forward across the outgoing half-edge, backward across the incoming one; every step
      // visits a new corner, so a walk ends even on inconsistent twins.
      std::int64_t next = -1;
      if (!w.backward) {
        const std::int64_t t = twin[w.c];
        if (t >= 0) {
          next = 3 * (t / 3) + (t % 3 + 1) % 3;
          if (visited[next]) next = -2;  // the fan closed
        } else {
          w.backward = true;  // the boundary: walk back from the first corner
          w.c = w.first;
        }
      }
      if (w.backward) {
        const std::int64_t t = twin[3 * (w.c / 3) + (w.c % 3 + 2) % 3];
        next = t >= 0 && !visited[t] ? t : -2;
      }
      if (next >= 0) {
        visited[next] = true;
        w.c = next;
        __builtin_prefetch(w.backward ? &twin[3 * (next / 3) + (next % 3 + 2) % 3] : &twin[next]);
        ++i;
      } else {
        lane[i] = lane[--n_active];
        poller.tick();
      }
    }
    start_walks();
  }
  for (const std::int64_t c : second) {
    if (!visited[c]) fans[faces[c]] = 2;
  }
  return fans;
}

}  // namespace crustmesh
