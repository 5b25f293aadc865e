cmake_minimum_required(VERSION 3.18)
project(crustmesh_native LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(Python 3.10 COMPONENTS Interpreter Development.Module REQUIRED)
execute_process(
  COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
  OUTPUT_STRIP_TRAILING_WHITESPACE OUTPUT_VARIABLE nanobind_ROOT)
find_package(nanobind CONFIG REQUIRED)

# CGAL from the system (Debian/Ubuntu: libcgal-dev). Header-only.
find_package(CGAL QUIET)
if(NOT CGAL_FOUND)
  message(FATAL_ERROR
    "crustmesh: CGAL was not found, and crustmesh cannot be installed without it (its native "
    "module runs the Delaunay triangulations, the umbrella filter and the power crust). "
    "On Debian/Ubuntu: sudo apt-get install g++ cmake libcgal-dev libgmp-dev libmpfr-dev "
    "libboost-dev libtbb-dev (or run scripts/setup.sh), then install crustmesh again; "
    "elsewhere, install CGAL 5.x and set CGAL_DIR to the folder holding CGALConfig.cmake.")
endif()
find_package(TBB QUIET)
# CGAL's parallel insertion needs its concurrent triangulation data structure, which costs every
# triangulation ~10-25% even when it inserts sequentially (measured: 1M torus samples 55-61 s
# against 44-49 s for CGAL's sequential one), and on 2 cores parallel insertion itself was no
# faster. So it is opt-in; TBB still runs the other parallel loops (cpp/parallel.hpp).
option(CRUSTMESH_PARALLEL_DELAUNAY
       "Build CGAL's parallel Delaunay/regular insertion (TBB) into crustmesh._native" OFF)

# Every kernel is a cpp/*.cpp file; bind_*.cpp files register their Python functions themselves.
file(GLOB NATIVE_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cpp/*.cpp")
# NOMINSIZE: nanobind would append -Os, which made the CGAL kernels 10-40% slower than -O3.
nanobind_add_module(_native NB_STATIC NOMINSIZE ${NATIVE_SOURCES})
target_include_directories(_native PRIVATE cpp)
target_link_libraries(_native PRIVATE CGAL::CGAL)
if(TBB_FOUND)
  target_link_libraries(_native PRIVATE TBB::tbb TBB::tbbmalloc)
  target_compile_definitions(_native PRIVATE CGAL_LINKED_WITH_TBB CRUSTMESH_WITH_TBB)
  if(CRUSTMESH_PARALLEL_DELAUNAY)
    target_compile_definitions(_native PRIVATE CRUSTMESH_PARALLEL_DELAUNAY)
    message(STATUS "crustmesh: TBB found, parallel loops and parallel triangulation enabled")
  else()
    message(STATUS "crustmesh: TBB found, parallel loops enabled, sequential triangulation "
                   "(CRUSTMESH_PARALLEL_DELAUNAY=ON builds parallel insertion)")
  endif()
else()
  if(CRUSTMESH_PARALLEL_DELAUNAY)
    message(WARNING "crustmesh: CRUSTMESH_PARALLEL_DELAUNAY=ON needs TBB (libtbb-dev), which "
                    "was not found: building the sequential triangulation")
  endif()
  message(STATUS "crustmesh: TBB not found, sequential loops and triangulation")
endif()
target_compile_definitions(_native PRIVATE CGAL_NO_GMP_NO_MPFR_DIAGNOSTIC)
# CGAL's TDS keeps a thread_local hash map that every point insertion reads (_insert_in_small_hole).
# In a shared library the default TLS model calls __tls_get_addr for each access (5% of the
# insertion profile; a program like the plain CGAL peer reads it at a fixed offset instead).
# TLS descriptors (gnu2) make the access a cheap indirect load and stay valid for dlopen.
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-mtls-dialect=gnu2 CRUSTMESH_HAS_TLS_GNU2)
if(CRUSTMESH_HAS_TLS_GNU2)
  target_compile_options(_native PRIVATE -mtls-dialect=gnu2)
endif()
install(TARGETS _native LIBRARY DESTINATION crustmesh)
