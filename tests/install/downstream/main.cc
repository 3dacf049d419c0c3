// Uses the installed library: poles of the 1-DOF rig's closed loop (thesis 000).
#include <quadlab/lti/analysis.h>
#include <quadlab/version.h>

#include <cmath>
#include <cstdio>

int main() {
  quadlab::Matrix A(2, 2);
  A << 0, 1, -260.51213, -26.66667;
  const auto p = quadlab::lti::sorted_eigenvalues(A);
  std::printf("quadlab %s: poles %.6f%+.6fj\n", QUADLAB_VERSION_STRING, p(1).real(), p(1).imag());
  return std::abs(p(1).imag() - 9.095842) < 1e-5 ? 0 : 1;
}
