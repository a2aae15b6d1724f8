#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "wayguide/planners/ordering.hpp"

namespace wayguide::planners {
namespace {

Eigen::MatrixXd random_euclidean(std::size_t places, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 10.0);
  std::vector<Eigen::Vector3d> p(places + 1);
  for (auto& q : p) q = {u(rng), u(rng), u(rng)};
  const auto n = static_cast<Eigen::Index>(p.size());
  Eigen::MatrixXd c(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j)
      c(i, j) = (p[static_cast<std::size_t>(i)] - p[static_cast<std::size_t>(j)]).norm();
  return c;
}

double brute_force(const Eigen::MatrixXd& cost, std::optional<std::size_t> final_node) {
  std::vector<std::size_t> order(static_cast<std::size_t>(cost.rows()) - 1);
  std::iota(order.begin(), order.end(), 1);
  double best = std::numeric_limits<double>::infinity();
  do {
    if (final_node && order.back() != *final_node) continue;
    best = std::min(best, order_cost(cost, order));
  } while (std::next_permutation(order.begin(), order.end()));
  return best;
}

bool is_permutation_of_places(const std::vector<std::size_t>& order, std::size_t n) {
  std::vector<std::size_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  std::vector<std::size_t> expected(n);
  std::iota(expected.begin(), expected.end(), 1);
  return sorted == expected;
}

TEST(HeldKarp, EqualsBruteForceOnRandomInstancesUpToTenPlaces) {
  std::mt19937 rng(42);
  for (std::size_t n = 1; n <= 10; ++n) {
    const int instances = n <= 8 ? 6 : 2;
    for (int k = 0; k < instances; ++k) {
      const Eigen::MatrixXd c = random_euclidean(n, rng);
      const Ordering exact = order_exact(c);
      ASSERT_TRUE(is_permutation_of_places(exact.order, n));
      EXPECT_TRUE(exact.exact);
      EXPECT_NEAR(exact.cost, brute_force(c, std::nullopt), 1e-9) << n << " places";
      EXPECT_NEAR(exact.cost, order_cost(c, exact.order), 1e-12);
    }
  }
}

TEST(HeldKarp, EqualsBruteForceWithAFixedFinalPlace) {
  std::mt19937 rng(7);
  for (std::size_t n = 2; n <= 8; ++n) {
    const Eigen::MatrixXd c = random_euclidean(n, rng);
    const std::size_t final_node = 1 + (n * 7) % n;
    const Ordering exact = order_exact(c, final_node);
    ASSERT_TRUE(is_permutation_of_places(exact.order, n));
    EXPECT_EQ(exact.order.back(), final_node);
    EXPECT_NEAR(exact.cost, brute_force(c, final_node), 1e-9) << n << " places";
  }
}

TEST(HeldKarp, HandlesAsymmetricCosts) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(1.0, 5.0);
  Eigen::MatrixXd c(7, 7);
  for (Eigen::Index i = 0; i < 7; ++i)
    for (Eigen::Index j = 0; j < 7; ++j) c(i, j) = i == j ? 0.0 : u(rng);
  EXPECT_NEAR(order_exact(c).cost, brute_force(c, std::nullopt), 1e-12);
}

// The heuristic's stated bound (docs/planning.md): within 2 % of the optimum on random Euclidean
// instances of 5 to 12 places; equal on most.
TEST(OrderingHeuristic, WithinTwoPercentOfExactOnRandomInstances) {
  std::mt19937 rng(2021);
  double worst = 0.0;
  int equal = 0, total = 0;
  for (std::size_t n = 5; n <= 12; ++n) {
    for (int k = 0; k < 25; ++k) {
      const Eigen::MatrixXd c = random_euclidean(n, rng);
      const std::optional<std::size_t> final_node =
          k % 3 == 0 ? std::optional<std::size_t>(1 + static_cast<std::size_t>(k) % n)
                     : std::nullopt;
      const Ordering exact = order_exact(c, final_node);
      const Ordering heuristic = order_heuristic(c, final_node);
      ASSERT_TRUE(is_permutation_of_places(heuristic.order, n));
      if (final_node) EXPECT_EQ(heuristic.order.back(), *final_node);
      EXPECT_GE(heuristic.cost, exact.cost - 1e-9);
      const double excess = heuristic.cost / exact.cost - 1.0;
      worst = std::max(worst, excess);
      equal += excess < 1e-9;
      ++total;
      EXPECT_LE(excess, 0.02) << n << " places, instance " << k;
    }
  }
  RecordProperty("worst_excess_percent", std::to_string(100.0 * worst));
  RecordProperty("equal_to_exact", std::to_string(equal) + "/" + std::to_string(total));
  std::printf("heuristic vs exact: worst %.3f %%, equal on %d of %d\n", 100.0 * worst, equal,
              total);
}

TEST(OrderVisits, SwitchesToTheHeuristicAboveTheExactLimit) {
  std::mt19937 rng(5);
  const Eigen::MatrixXd c = random_euclidean(9, rng);
  OrderingParams params;
  params.exact_limit = 8;
  EXPECT_FALSE(order_visits(c, std::nullopt, params).exact);
  params.exact_limit = 9;
  EXPECT_TRUE(order_visits(c, std::nullopt, params).exact);
}

TEST(Ordering, RejectsBadInput) {
  EXPECT_THROW(order_exact(Eigen::MatrixXd::Zero(3, 4)), std::invalid_argument);
  Eigen::MatrixXd c = Eigen::MatrixXd::Ones(4, 4);
  EXPECT_THROW(order_exact(c, 4), std::invalid_argument);
  EXPECT_THROW(order_heuristic(c, 0), std::invalid_argument);
  c(1, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(order_exact(c), std::invalid_argument);
  OrderingParams params;
  params.exact_limit = 17;
  EXPECT_THROW(params.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace wayguide::planners
