#include "quadlab/sim/references.h"

#include <fmt/format.h>

#include "quadlab/core/error.h"

namespace quadlab::sim {

Trajectory parse_trajectory(const std::string& name) {
  if (name == "circle") return Trajectory::kCircle;
  if (name == "helix") return Trajectory::kHelix;
  if (name == "complex-helix" || name == "complex_helix") return Trajectory::kComplexHelix;
  throw InputError(fmt::format("unknown trajectory '{}' (expected circle, helix or complex-helix)", name));
}

const char* to_string(Trajectory t) {
  switch (t) {
    case Trajectory::kCircle: return "circle";
    case Trajectory::kHelix: return "helix";
    case Trajectory::kComplexHelix: return "complex_helix";
    case Trajectory::kBenchHelix: return "bench_helix";
  }
  return "?";
}

}  // namespace quadlab::sim
