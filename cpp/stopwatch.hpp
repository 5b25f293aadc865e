// Wall-clock seconds per named stage, reported to Python as [(stage, seconds)].
#pragma once

#include <chrono>
#include <string>
#include <utility>
#include <vector>

namespace crustmesh {

using Timings = std::vector<std::pair<std::string, double>>;

class Stopwatch {
 public:
  explicit Stopwatch(Timings& out) : out_(out) {}
  // Records the time since the last lap (or construction) under `name`.
  void lap(const char* name) {
    const auto now = std::chrono::steady_clock::now();
    out_.emplace_back(name, std::chrono::duration<double>(now - last_).count());
    last_ = now;
  }

 private:
  Timings& out_;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

}  // namespace crustmesh
