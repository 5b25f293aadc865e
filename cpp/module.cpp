// The native module: collects the functions every bind_*.cpp registered.
#include <CGAL/version.h>

#include "bindings.hpp"
#include "interrupt.hpp"
#include "triangulation.hpp"

namespace nb = nanobind;

std::vector<crustmesh::Binder>& crustmesh::binders() {
  static std::vector<Binder> all;
  return all;
}

namespace {

// Runs Python's pending signal handlers; true when one raised (KeyboardInterrupt, SystemExit).
bool python_signal_raised() {
  nb::gil_scoped_acquire acquire;
  return PyErr_CheckSignals() != 0;
}

}  // namespace

NB_MODULE(_native, m) {
  m.doc() = "CGAL-backed kernels of crustmesh; NumPy arrays in and out, the GIL released.";
  // Geometric failures (coplanar input) arrive as ArithmeticError; the Python layer turns them
  // into DegenerateInputError. std::invalid_argument arrives as ValueError. A kernel stopped by
  // a signal re-raises what the signal handler raised.
  nb::register_exception_translator([](const std::exception_ptr& p, void*) {
    try {
      std::rethrow_exception(p);
    } catch (const std::domain_error& e) {
      PyErr_SetString(PyExc_ArithmeticError, e.what());
    } catch (const crustmesh::Interrupted&) {
      if (!PyErr_Occurred()) PyErr_SetNone(PyExc_KeyboardInterrupt);
    }
  });
  crustmesh::interrupt_checker().store(&python_signal_raised);
  m.attr("cgal_version") = CGAL_VERSION_STR;
  // parallel: CGAL's parallel insertion is built in (CRUSTMESH_PARALLEL_DELAUNAY);
  // tbb: the chunked loops (poles, cocone, umbrella filter) run on TBB threads.
  m.attr("parallel") = crustmesh::kParallel;
  m.attr("tbb") = crustmesh::kTbb;
  for (crustmesh::Binder bind : crustmesh::binders()) bind(m);
}
