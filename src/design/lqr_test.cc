#include "quadlab/design/lqr.h"

#include <gtest/gtest.h>

#include <cmath>

#include "quadlab/core/error.h"
#include "testdata_6dof.h"

namespace quadlab::design {
namespace {

TEST(Lqr, Altitude) {
  const auto l = testdata::altitude();
  const auto r = lqr(l.A, l.B, l.Q, l.R);
  std::cout << r.K << "\n" << r.poles.transpose() << "\n";
}
TEST(Lqr, Xy) {
  const auto l = testdata::xy();
  const auto r = lqr(l.A, l.B, l.Q, l.R);
  std::cout << r.K << "\n" << r.poles.transpose() << "\n";
}
TEST(Lqr, Attitude) {
  const auto l = testdata::attitude();
  const auto r = lqr(l.A, l.B, l.Q, l.R);
  std::cout << r.K << "\n" << r.poles.transpose() << "\n" << r.residual << "\n";
  for (auto& w : r.warnings) std::cout << w << "\n";
}

}  // namespace
}  // namespace quadlab::design
