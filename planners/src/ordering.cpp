#include "wayguide/planners/ordering.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace wayguide::planners {
namespace {

constexpr std::size_t kMaxExact = 16;
constexpr double kInf = std::numeric_limits<double>::infinity();

void check_problem(const Eigen::MatrixXd& cost, std::optional<std::size_t> final_node) {
  if (cost.rows() != cost.cols() || cost.rows() < 1) {
    std::ostringstream msg;
    msg << "the cost matrix must be square with at least one row, got " << cost.rows() << "x"
        << cost.cols();
    throw std::invalid_argument(msg.str());
  }
  if (!cost.allFinite()) throw std::invalid_argument("the cost matrix has a non-finite entry");
  const auto n = static_cast<std::size_t>(cost.rows()) - 1;
  if (final_node && (*final_node < 1 || *final_node > n)) {
    std::ostringstream msg;
    msg << "the fixed final node must be in 1.." << n << ", got " << *final_node;
    throw std::invalid_argument(msg.str());
  }
}

double c(const Eigen::MatrixXd& cost, std::size_t i, std::size_t j) {
  return cost(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
}

// First-improvement local search over a move family; `apply` builds the candidate.
bool improve_two_opt(const Eigen::MatrixXd& cost, std::vector<std::size_t>& order, bool fixed_last,
                     double& best) {
  const std::size_t n = order.size();
  const std::size_t last_movable = fixed_last ? n - 1 : n;  // positions [0, last_movable)
  bool improved = false;
  for (std::size_t i = 0; i + 1 < last_movable; ++i) {
    for (std::size_t j = i + 1; j < last_movable; ++j) {
      std::reverse(order.begin() + static_cast<long>(i), order.begin() + static_cast<long>(j) + 1);
      const double candidate = order_cost(cost, order);
      if (candidate < best - 1e-12) {
        best = candidate;
        improved = true;
      } else {
        std::reverse(order.begin() + static_cast<long>(i),
                     order.begin() + static_cast<long>(j) + 1);
      }
    }
  }
  return improved;
}

bool improve_or_opt(const Eigen::MatrixXd& cost, std::vector<std::size_t>& order, bool fixed_last,
                    double& best) {
  const std::size_t n = order.size();
  const std::size_t movable = fixed_last ? n - 1 : n;
  bool improved = false;
  for (std::size_t run = 1; run <= 3 && run < movable; ++run) {
    for (std::size_t i = 0; i + run <= movable; ++i) {
      for (bool reversed : {false, true}) {
        std::vector<std::size_t> segment(order.begin() + static_cast<long>(i),
                                         order.begin() + static_cast<long>(i + run));
        if (reversed) std::reverse(segment.begin(), segment.end());
        std::vector<std::size_t> rest;
        rest.reserve(n - run);
        for (std::size_t k = 0; k < n; ++k)
          if (k < i || k >= i + run) rest.push_back(order[k]);
        const std::size_t rest_movable = movable - run;
        for (std::size_t pos = 0; pos <= rest_movable; ++pos) {
          if (pos == i && !reversed) continue;  // the current order
          std::vector<std::size_t> candidate(rest.begin(), rest.begin() + static_cast<long>(pos));
          candidate.insert(candidate.end(), segment.begin(), segment.end());
          candidate.insert(candidate.end(), rest.begin() + static_cast<long>(pos), rest.end());
          const double value = order_cost(cost, candidate);
          if (value < best - 1e-12) {
            best = value;
            order = std::move(candidate);
            return true;  // indices are stale now: restart the scan
          }
        }
      }
    }
  }
  return improved;
}

}  // namespace

void OrderingParams::validate() const {
  validate_fields(*this, "planning");
  if (exact_limit > kMaxExact) {
    std::ostringstream msg;
    msg << "planning.exact_limit must be <= " << kMaxExact
        << " (Held-Karp needs 2^n n memory), got " << exact_limit;
    throw std::invalid_argument(msg.str());
  }
}

double order_cost(const Eigen::MatrixXd& cost, const std::vector<std::size_t>& order) {
  double total = 0.0;
  std::size_t previous = 0;
  for (std::size_t node : order) {
    total += c(cost, previous, node);
    previous = node;
  }
  return total;
}

Ordering order_exact(const Eigen::MatrixXd& cost, std::optional<std::size_t> final_node) {
  check_problem(cost, final_node);
  const auto n = static_cast<std::size_t>(cost.rows()) - 1;
  if (n > kMaxExact) {
    std::ostringstream msg;
    msg << "Held-Karp takes at most " << kMaxExact << " places, got " << n;
    throw std::invalid_argument(msg.str());
  }
  Ordering result;
  result.exact = true;
  if (n == 0) return result;

  // dp[mask * n + j]: cheapest path from node 0 through the places in `mask`, ending at place j
  // (bit j ↔ node j + 1).
  const std::size_t masks = std::size_t{1} << n;
  std::vector<double> dp(masks * n, kInf);
  std::vector<unsigned char> parent(masks * n, 0);
  for (std::size_t j = 0; j < n; ++j) dp[(std::size_t{1} << j) * n + j] = c(cost, 0, j + 1);
  for (std::size_t mask = 1; mask < masks; ++mask) {
    for (std::size_t j = 0; j < n; ++j) {
      const double here = dp[mask * n + j];
      if (!(mask & (std::size_t{1} << j)) || here == kInf) continue;
      // A fixed final place is only ever appended last.
      if (final_node && j + 1 == *final_node && mask != masks - 1) continue;
      for (std::size_t k = 0; k < n; ++k) {
        if (mask & (std::size_t{1} << k)) continue;
        const std::size_t next = mask | (std::size_t{1} << k);
        const double value = here + c(cost, j + 1, k + 1);
        if (value < dp[next * n + k]) {
          dp[next * n + k] = value;
          parent[next * n + k] = static_cast<unsigned char>(j);
        }
      }
    }
  }
  const std::size_t full = masks - 1;
  std::size_t last = 0;
  double best = kInf;
  for (std::size_t j = 0; j < n; ++j) {
    if (final_node && j + 1 != *final_node) continue;
    if (dp[full * n + j] < best) {
      best = dp[full * n + j];
      last = j;
    }
  }
  std::vector<std::size_t> reversed;
  std::size_t mask = full;
  std::size_t j = last;
  while (true) {
    reversed.push_back(j + 1);
    const std::size_t previous_mask = mask & ~(std::size_t{1} << j);
    if (previous_mask == 0) break;
    j = parent[mask * n + j];
    mask = previous_mask;
  }
  result.order.assign(reversed.rbegin(), reversed.rend());
  result.cost = order_cost(cost, result.order);
  return result;
}

Ordering order_heuristic(const Eigen::MatrixXd& cost, std::optional<std::size_t> final_node) {
  check_problem(cost, final_node);
  const auto n = static_cast<std::size_t>(cost.rows()) - 1;
  Ordering result;
  if (n == 0) {
    result.exact = true;
    return result;
  }
  const bool fixed_last = final_node.has_value();
  result.cost = kInf;
  // One start per choice of first place: nearest neighbour from there (keeping a fixed final
  // place for the end), then 2-opt and Or-opt to a local optimum. The best of the n runs wins.
  for (std::size_t first = 1; first <= n; ++first) {
    if (final_node && first == *final_node && n > 1) continue;
    std::vector<bool> visited(n + 1, false);
    visited[0] = true;
    if (final_node) visited[*final_node] = true;
    std::vector<std::size_t> order{first};
    visited[first] = true;
    std::size_t current = first;
    const std::size_t free_count = final_node ? n - 1 : n;
    while (order.size() < free_count) {
      std::size_t best = 0;
      double best_cost = kInf;
      for (std::size_t k = 1; k <= n; ++k) {
        if (!visited[k] && c(cost, current, k) < best_cost) {
          best_cost = c(cost, current, k);
          best = k;
        }
      }
      visited[best] = true;
      order.push_back(best);
      current = best;
    }
    if (final_node && order.back() != *final_node) order.push_back(*final_node);

    double value = order_cost(cost, order);
    bool improved = true;
    while (improved) {
      improved = improve_two_opt(cost, order, fixed_last, value);
      while (improve_or_opt(cost, order, fixed_last, value)) improved = true;
    }
    if (value < result.cost - 1e-12) {
      result.cost = value;
      result.order = order;
    }
  }
  result.cost = order_cost(cost, result.order);
  result.exact = n <= 2;  // the moves reach every order when n ≤ 2
  return result;
}

Ordering order_visits(const Eigen::MatrixXd& cost, std::optional<std::size_t> final_node,
                      const OrderingParams& params) {
  params.validate();
  const auto n = static_cast<std::size_t>(std::max<Eigen::Index>(cost.rows() - 1, 0));
  return n <= params.exact_limit ? order_exact(cost, final_node)
                                 : order_heuristic(cost, final_node);
}

}  // namespace wayguide::planners
