#pragma once
/// @file
/// The visiting order: the open path from node 0 (the start) through every other node of a cost
/// matrix that minimises the total cost, optionally ending at a fixed node.
///
/// Exact: Held–Karp dynamic programming, D(S, j) = min_{i ∈ S∖{j}} D(S∖{j}, i) + c(i, j) over the
/// subsets S of places, O(2ⁿ n²) time and O(2ⁿ n) memory. Heuristic: nearest neighbour from each
/// choice of first place, each improved to a local optimum by 2-opt (reverse a stretch) and Or-opt
/// (move a run of 1–3 places, possibly reversed); the best wins. O(n⁴) per pass, fine to ~50.

#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "wayguide/fields.hpp"

namespace wayguide::planners {

struct OrderingParams {
  /// Held–Karp up to this many places (excluding the start), the heuristic beyond; at most 16.
  std::size_t exact_limit = 12;

  /// The field, once (wayguide/fields.hpp), for validate(), the reader of a scenario's
  /// `planning` section and the table in docs/planning.md. Its ceiling of 16 is no FieldRule:
  /// validate() checks it by hand.
  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    v.field({"exact_limit", "",
             "Held–Karp up to this many places (the start not counted), the heuristic beyond; "
             "at most 16"},
            self.exact_limit);
  }

  /// Throws std::invalid_argument naming the field and the bad value.
  void validate() const;
};

struct Ordering {
  std::vector<std::size_t> order;  ///< nodes 1..n in visiting order (the start, node 0, left out)
  double cost = 0.0;               ///< total cost from node 0 along `order`
  bool exact = false;              ///< true when proven optimal (Held–Karp)
};

/// Cost of visiting `order` from node 0.
double order_cost(const Eigen::MatrixXd& cost, const std::vector<std::size_t>& order);

/// Held–Karp. `cost` is (n+1)×(n+1), finite, n ≤ 16; `final_node` in 1..n when given.
/// Throws std::invalid_argument on a bad matrix or node.
Ordering order_exact(const Eigen::MatrixXd& cost, std::optional<std::size_t> final_node = {});

/// Multi-start nearest neighbour + 2-opt + Or-opt; deterministic (ties go to the lower index).
Ordering order_heuristic(const Eigen::MatrixXd& cost, std::optional<std::size_t> final_node = {});

/// Exact up to params.exact_limit places, heuristic beyond.
Ordering order_visits(const Eigen::MatrixXd& cost, std::optional<std::size_t> final_node,
                      const OrderingParams& params);

}  // namespace wayguide::planners
