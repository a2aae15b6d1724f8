// The Newey–West sum of the output error's standard errors against its definition, summed lag by
// lag: the window-sum form must give the same matrix for every bandwidth, zero and past the
// record's length included.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "channel_fit.hpp"

namespace wayguide::estimators {
namespace {

using Vector = Eigen::Matrix<double, kParameterCount, 1>;
using Matrix = Eigen::Matrix<double, kParameterCount, kParameterCount>;

// Σ_{|l| ≤ L} (1 − |l|/(L + 1)) Σ_t w_t w_{t−l}ᵀ, as written.
Matrix by_definition(const std::vector<Vector>& w, int bandwidth) {
  Matrix s = Matrix::Zero();
  const int n = static_cast<int>(w.size());
  for (int l = -bandwidth; l <= bandwidth; ++l) {
    const double weight = 1.0 - std::abs(l) / (bandwidth + 1.0);
    for (int t = 0; t < n; ++t) {
      if (t - l < 0 || t - l >= n) continue;
      s += weight * w[static_cast<std::size_t>(t)] * w[static_cast<std::size_t>(t - l)].transpose();
    }
  }
  return s;
}

std::vector<Vector> correlated_samples(int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  std::vector<Vector> w(static_cast<std::size_t>(n));
  Vector state = Vector::Zero();
  for (auto& x : w) {  // AR(1), so that the lags carry weight
    for (int i = 0; i < kParameterCount; ++i) state[i] = 0.8 * state[i] + normal(rng);
    x = state;
  }
  return w;
}

TEST(NeweyWest, WindowSumsEqualTheLagByLagDefinition) {
  for (const int n : {1, 2, 7, 300}) {
    const std::vector<Vector> w = correlated_samples(n, 17u + static_cast<unsigned>(n));
    for (const int bandwidth : {0, 1, 2, 5, 40, n - 1, n, n + 3}) {
      if (bandwidth < 0) continue;
      const Matrix expected = by_definition(w, bandwidth);
      const Matrix actual = detail::newey_west(w, bandwidth);
      EXPECT_LE((actual - expected).cwiseAbs().maxCoeff(), 1e-12 * expected.cwiseAbs().maxCoeff())
          << "n " << n << " bandwidth " << bandwidth;
      EXPECT_LE((actual - actual.transpose()).cwiseAbs().maxCoeff(), 0.0)
          << "not symmetric: n " << n << " bandwidth " << bandwidth;
    }
  }
}

TEST(NeweyWest, BandwidthZeroIsTheSumOfOuterProducts) {
  const std::vector<Vector> w = correlated_samples(50, 3u);
  Matrix expected = Matrix::Zero();
  for (const Vector& x : w) expected += x * x.transpose();
  EXPECT_LE((detail::newey_west(w, 0) - expected).cwiseAbs().maxCoeff(),
            1e-13 * expected.cwiseAbs().maxCoeff());
}

}  // namespace
}  // namespace wayguide::estimators
