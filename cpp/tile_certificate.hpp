// The two per-facet passes of a tile's cocone certificate (crustmesh.tiles._certify): the
// NumPy module sets up the balls, reaches and pole bounds; these loops walk the facets.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace crustmesh {

// Read-only views of the arrays both passes walk, row-major as NumPy holds them.
struct CertificateInput {
  const double* points;          // (n, 3)
  const std::int64_t* tetrahedra;  // (m, 4), positively oriented
  const std::int64_t* neighbours;  // (m, 4), -1 across the hull
  const double* centres;         // (m, 3), NaN where not computed or flat
  const std::int64_t* tet;       // (f,) the facets: tetrahedron and local face
  const std::int64_t* face;      // (f,)
  std::size_t n_facets;
  const double* axis;            // (n, 3) unit pole vectors, 0 where unknown
};

// Pass 1: how far each sample's Voronoi cell strays from its pole line within `reach`.
struct PoleSpread {
  std::vector<double> lateral;     // (n,)
  std::vector<std::uint8_t> rays;  // (n, 2): a ray leaves along +axis / -axis
  std::vector<std::uint8_t> bad;   // (n,): next to a facet without a finite dual edge
};

PoleSpread pole_spread(const CertificateInput& in, std::size_t n, const double* reach);

// Pass 2: each owned facet's decision and each checked sample's completeness.
struct DecisionInput {
  const double* wide;            // (n,) sin of the widened cocone angle
  const double* narrow;          // (n,) sin of the narrowed one
  const std::uint8_t* core;      // (n,)
  const std::uint8_t* check;     // (n,)
  std::array<double, 3> lo, hi;  // B' (NaN: none)
  const std::uint8_t* has_extra;  // (n,)
  const double* extra_lo;        // (n, 3)
  const double* extra_hi;        // (n, 3)
};

struct Decisions {
  std::vector<std::uint8_t> incomplete;  // (n,)
  std::int64_t n_flat = 0;
  std::vector<std::int64_t> uncertain, accepted, rejected;  // (k, 3) ascending per row
};

Decisions decide_facets(const CertificateInput& in, std::size_t n, const DecisionInput& dec);

}  // namespace crustmesh
