// The native module: collects the functions every bind_*.cpp registered.
#include <CGAL/version.h>

#include "bindings.hpp"
#include "triangulation.hpp"

namespace nb = nanobind;

std::vector<crustmesh::Binder>& crustmesh::binders() {
  static std::vector<Binder> all;
  return all;
}

NB_MODULE(_native, m) {
  m.doc() = "CGAL-backed kernels of crustmesh; NumPy arrays in and out, the GIL released.";
  // Geometric failures (coplanar input) arrive as ArithmeticError; the Python layer turns them
  // into DegenerateInputError. std::invalid_argument arrives as ValueError.
  nb::register_exception_translator([](const std::exception_ptr& p, void*) {
    try {
      std::rethrow_exception(p);
    } catch (const std::domain_error& e) {
      PyErr_SetString(PyExc_ArithmeticError, e.what());
    }
  });
  m.attr("cgal_version") = CGAL_VERSION_STR;
  m.attr("parallel") = crustmesh::kParallel;
  for (crustmesh::Binder bind : crustmesh::binders()) bind(m);
}
