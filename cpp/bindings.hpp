// Each bind_*.cpp registers its functions here at static-initialisation time, so a new kernel
// needs no edit to module.cpp or CMakeLists.txt.
#pragma once

#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>

#include <cstdint>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <vector>

namespace crustmesh {

using Binder = void (*)(nanobind::module_&);
std::vector<Binder>& binders();

struct RegisterBindings {
  explicit RegisterBindings(Binder binder) { binders().push_back(binder); }
};

using PointsArray =
    nanobind::ndarray<const double, nanobind::shape<-1, 3>, nanobind::c_contig, nanobind::device::cpu>;
using FacesArray = nanobind::ndarray<const std::int64_t, nanobind::shape<-1, 3>, nanobind::c_contig,
                                     nanobind::device::cpu>;
template <std::size_t Cols>
using IndexArray = nanobind::ndarray<nanobind::numpy, std::int64_t, nanobind::shape<-1, Cols>>;

// Throws std::invalid_argument naming the first face row with an index outside [0, n).
inline void check_face_indices(const FacesArray& faces, std::int64_t n) {
  const std::int64_t* f = faces.data();
  for (std::size_t k = 0; k < 3 * faces.shape(0); ++k) {
    if (f[k] < 0 || f[k] >= n) {
      throw std::invalid_argument("faces row " + std::to_string(k / 3) + " has index " +
                                  std::to_string(f[k]) + " outside [0, " + std::to_string(n) +
                                  ")");
    }
  }
}

// Moves a vector into a NumPy array of shape (size / Cols, Cols) that owns it.
template <std::size_t Cols>
IndexArray<Cols> to_numpy(std::vector<std::int64_t>&& data) {
  auto* heap = new std::vector<std::int64_t>(std::move(data));
  nanobind::capsule owner(
      heap, [](void* p) noexcept { delete static_cast<std::vector<std::int64_t>*>(p); });
  return IndexArray<Cols>(heap->data(), {heap->size() / Cols, Cols}, owner);
}

// Moves a vector into a NumPy array of the given shape that owns it.
template <typename T>
nanobind::ndarray<nanobind::numpy, T> owned(std::vector<T>&& data,
                                            std::initializer_list<std::size_t> shape) {
  auto* heap = new std::vector<T>(std::move(data));
  nanobind::capsule owner(heap, [](void* p) noexcept { delete static_cast<std::vector<T>*>(p); });
  return nanobind::ndarray<nanobind::numpy, T>(heap->data(), shape, owner);
}

inline void require_rows(const PointsArray& points, std::size_t minimum) {
  if (points.shape(0) < minimum) {
    throw std::invalid_argument("points must have at least " + std::to_string(minimum) +
                                " rows; got " + std::to_string(points.shape(0)));
  }
}

}  // namespace crustmesh
