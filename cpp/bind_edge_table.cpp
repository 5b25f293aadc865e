#include <string>

#include "bindings.hpp"
#include "edge_table.hpp"

namespace nb = nanobind;
using namespace crustmesh;

namespace {

using HalfArray = nb::ndarray<const std::int64_t, nb::shape<-1>, nb::c_contig, nb::device::cpu>;

// Refuses what the kernels assume: indices in [0, n), three distinct ones per face.
void check_faces(const FacesArray& faces, std::int64_t n) {
  const std::int64_t* f = faces.data();
  for (std::size_t r = 0; r < faces.shape(0); ++r) {
    for (int j = 0; j < 3; ++j) {
      if (f[3 * r + j] < 0 || f[3 * r + j] >= n) {
        throw std::invalid_argument("faces[" + std::to_string(r) + ", " + std::to_string(j) +
                                    "] = " + std::to_string(f[3 * r + j]) +
                                    " is outside [0, " + std::to_string(n) + ")");
      }
    }
    if (f[3 * r] == f[3 * r + 1] || f[3 * r + 1] == f[3 * r + 2] || f[3 * r + 2] == f[3 * r]) {
      throw std::invalid_argument("faces row " + std::to_string(r) + " repeats a vertex");
    }
  }
}

void bind(nb::module_& m) {
  m.def(
      "edge_table",
      [](const FacesArray& faces, std::int64_t n) {
        if (n < 0) throw std::invalid_argument("n must be >= 0; got " + std::to_string(n));
        check_faces(faces, n);
        EdgeTable table;
        {
          nb::gil_scoped_release release;
          table = edge_table(faces.data(), faces.shape(0), static_cast<std::size_t>(n));
        }
        const std::size_t n_half = table.edge_of_half.size(), n_edges = table.count.size();
        nb::dict out;
        out["edge_of_half"] = owned(std::move(table.edge_of_half), {n_half});
        out["edges"] = owned(std::move(table.edges), {n_edges, 2});
        out["count"] = owned(std::move(table.count), {n_edges});
        out["first_half"] = owned(std::move(table.first_half), {n_edges});
        out["twin"] = owned(std::move(table.twin), {n_half});
        out["n_misoriented"] = table.n_misoriented;
        out["n_duplicate_faces"] = table.n_duplicate_faces;
        return out;
      },
      nb::arg("faces"), nb::arg("n"),
      "The edges of (K, 3) faces of distinct indices in [0, n). Half-edge h = 3 f + j runs\n"
      "faces[f, j] -> faces[f, (j + 1) % 3]. Returns a dict: 'edges' (E, 2) with lo < hi in\n"
      "lexicographic order, 'edge_of_half' (3K,), 'count' (E,) half-edges per edge,\n"
      "'first_half' (E,) the smallest half-edge of each edge, 'twin' (3K,) the other half of\n"
      "an edge in exactly two faces, else -1, 'n_misoriented' the edges in two faces that\n"
      "both traverse in the same direction, 'n_duplicate_faces' the faces whose vertex set\n"
      "repeats an earlier face's.");
  m.def(
      "oriented_fans",
      [](const FacesArray& faces, const HalfArray& twin, std::int64_t n) {
        if (n < 0) throw std::invalid_argument("n must be >= 0; got " + std::to_string(n));
        check_faces(faces, n);
        const std::int64_t n_half = 3 * static_cast<std::int64_t>(faces.shape(0));
        if (static_cast<std::int64_t>(twin.shape(0)) != n_half) {
          throw std::invalid_argument("twin must have 3 K = " + std::to_string(n_half) +
                                      " entries; got " + std::to_string(twin.shape(0)));
        }
        for (std::int64_t h = 0; h < n_half; ++h) {
          if (twin.data()[h] < -1 || twin.data()[h] >= n_half) {
            throw std::invalid_argument("twin[" + std::to_string(h) + "] = " +
                                        std::to_string(twin.data()[h]) + " is outside [-1, " +
                                        std::to_string(n_half) + ")");
          }
        }
        std::vector<std::int64_t> fans;
        {
          nb::gil_scoped_release release;
          fans = oriented_fans(faces.data(), faces.shape(0), twin.data(),
                               static_cast<std::size_t>(n));
        }
        return owned(std::move(fans), {static_cast<std::size_t>(n)});
      },
      nb::arg("faces"), nb::arg("twin"), nb::arg("n"),
      "Per vertex of (K, 3) faces: 0 unused, 1 if its corners form one fan, 2 if more; for a\n"
      "mesh whose 2-face edges are traversed in opposite directions and no edge is in more\n"
      "than two faces. `twin` (3K,) as edge_table returns it.");
}

const RegisterBindings registered(bind);

}  // namespace
