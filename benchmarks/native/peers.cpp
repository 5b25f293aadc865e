// Native peers for benchmarks/bench_peers.py, which compiles this at benchmark time against the
// system CGAL.
//
//   peers delaunay POINTS           one sequential Delaunay_triangulation_3 (EPICK) built from the
//                                   whole point range (CGAL's default: spatial sort, then insert)
//   peers afsr POINTS FACES         CGAL's advancing_front_surface_reconstruction, default
//                                   parameters; writes the faces to FACES as raw little-endian
//                                   int64 triples
//
// POINTS is a .npy file of float64 (N, 3), C order, or a raw file of float64 triples. Prints one
// JSON line: the wall seconds of the call alone (reading and writing excluded), the output's size
// and the process's peak resident memory (VmHWM) in GB.
#include <CGAL/Advancing_front_surface_reconstruction.h>
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;

namespace {

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// Reads (N, 3) float64 from .npy (little-endian '<f8', C order) or from raw triples.
std::vector<Point> read_points(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::size_t offset = 0;
  if (ends_with(path, ".npy")) {
    if (data.size() < 10 || data.compare(0, 6, "\x93NUMPY") != 0) {
      throw std::runtime_error(path + ": not a .npy file");
    }
    const unsigned major = static_cast<unsigned char>(data[6]);
    std::size_t header_len = 0;
    if (major == 1) {
      header_len =
          static_cast<unsigned char>(data[8]) | (static_cast<unsigned char>(data[9]) << 8);
      offset = 10 + header_len;
    } else {
      if (data.size() < 12) throw std::runtime_error(path + ": truncated .npy header");
      for (int k = 0; k < 4; ++k) {
        header_len |= std::size_t(static_cast<unsigned char>(data[8 + k])) << (8 * k);
      }
      offset = 12 + header_len;
    }
    const std::string header = data.substr(0, offset);
    if (header.find("'<f8'") == std::string::npos ||
        header.find("'fortran_order': False") == std::string::npos) {
      throw std::runtime_error(path + ": expected a C-order float64 array; header " +
                               header.substr(10));
    }
  }
  const std::size_t bytes = data.size() - offset;
  if (bytes % (3 * sizeof(double)) != 0) {
    throw std::runtime_error(path + ": " + std::to_string(bytes) +
                             " data bytes are not float64 triples");
  }
  std::vector<Point> points(bytes / (3 * sizeof(double)));
  const char* p = data.data() + offset;
  for (std::size_t i = 0; i < points.size(); ++i) {
    double xyz[3];
    std::memcpy(xyz, p + 3 * sizeof(double) * i, sizeof xyz);
    points[i] = Point(xyz[0], xyz[1], xyz[2]);
  }
  return points;
}

double peak_gb() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1e6;  // kB -> GB
  }
  return -1.0;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  if (!((mode == "delaunay" && argc == 3) || (mode == "afsr" && argc == 4))) {
    std::cerr << "usage: peers delaunay POINTS | peers afsr POINTS FACES\n";
    return 2;
  }
  try {
    const std::vector<Point> points = read_points(argv[2]);
    const auto start = std::chrono::steady_clock::now();
    if (mode == "delaunay") {
      const CGAL::Delaunay_triangulation_3<Kernel> dt(points.begin(), points.end());
      const double seconds = seconds_since(start);
      std::printf(
          "{\"seconds\": %.6f, \"vertices\": %zu, \"tetrahedra\": %zu, \"peak_gb\": %.4f}\n",
          seconds, dt.number_of_vertices(), dt.number_of_finite_cells(), peak_gb());
      return 0;
    }
    std::vector<std::array<std::size_t, 3>> facets;
    CGAL::advancing_front_surface_reconstruction(points.begin(), points.end(),
                                                 std::back_inserter(facets));
    const double seconds = seconds_since(start);
    std::vector<std::int64_t> flat;
    flat.reserve(3 * facets.size());
    for (const auto& f : facets) flat.insert(flat.end(), f.begin(), f.end());
    std::ofstream out(argv[3], std::ios::binary);
    out.write(reinterpret_cast<const char*>(flat.data()), flat.size() * sizeof(std::int64_t));
    if (!out) throw std::runtime_error(std::string(argv[3]) + ": cannot write");
    std::printf("{\"seconds\": %.6f, \"faces\": %zu, \"peak_gb\": %.4f}\n", seconds, facets.size(),
                peak_gb());
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "peers " << mode << ": " << e.what() << "\n";
    return 1;
  }
}
