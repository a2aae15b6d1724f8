#pragma once
/// @file
/// The worked example of docs/architecture.md ("Add a guidance law"): a law that lives outside
/// the library, here in the test binary. It commands the reference plus a proportional
/// correction, r̄ = η_{1:3} + k (η_{1:3} − r), ψ̄ = η4, and logs the size of that correction.

#include "wayguide/guidance/guidance.hpp"

namespace wayguide::example {

struct ProportionalParams {
  double gain = 0.5;  ///< k, dimensionless, in [0, 10]

  /// Throws std::invalid_argument naming the field and the value.
  void validate() const;
};

class ProportionalGuidance final : public Guidance {
 public:
  explicit ProportionalGuidance(const ProportionalParams& params);
  void reset(const GuidanceInput& /*initial*/) override {}
  GuidanceCommand update(const GuidanceInput& input) override;
  std::string name() const override { return "proportional"; }
  /// "correction": ‖r̄ − η_{1:3}‖, m; a column of its own in timeseries.csv.
  const std::vector<SignalInfo>& signals() const override;
  SignalValues signal_values() const override;

 private:
  ProportionalParams params_;
  double correction_ = 0.0;
};

}  // namespace wayguide::example
