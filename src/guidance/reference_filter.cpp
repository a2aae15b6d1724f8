#include "wayguide/guidance/reference_filter.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>

namespace wayguide {

void ReferenceFilterParams::validate() const {
  if (!(std::isfinite(pole) && pole > 0.0)) {
    std::ostringstream msg;
    msg << "reference.pole must be > 0, got " << pole;
    throw std::invalid_argument(msg.str());
  }
}

ReferenceFilter::ReferenceFilter(const ReferenceFilterParams& params)
    : params_((params.validate(), params)) {}

void ReferenceFilter::reset(const Eigen::Vector4d& initial) {
  sample_ = ReferenceSample{};
  sample_.eta = initial;
}

void ReferenceFilter::discretise(double dt) {
  const double p = params_.pole;
  // Augmented exponential exp([[A, B], [0, 0]] dt) = [[Φ, Γ], [0, 1]].
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 1) = 1.0;
  m(1, 2) = 1.0;
  m(2, 0) = -p * p * p;
  m(2, 1) = -3.0 * p * p;
  m(2, 2) = -3.0 * p;
  m(2, 3) = p * p * p;
  const Eigen::Matrix4d e = (m * dt).exp();
  phi_ = e.topLeftCorner<3, 3>();
  gamma_ = e.topRightCorner<3, 1>();
  cached_dt_ = dt;
}

void ReferenceFilter::step(const Eigen::Vector4d& target, double dt) {
  if (dt != cached_dt_) discretise(dt);
  Eigen::Matrix<double, 3, 4> x;
  x.row(0) = sample_.eta.transpose();
  x.row(1) = sample_.eta_dot.transpose();
  x.row(2) = sample_.eta_ddot.transpose();
  const Eigen::Matrix<double, 3, 4> next = phi_ * x + gamma_ * target.transpose();
  sample_.eta = next.row(0).transpose();
  sample_.eta_dot = next.row(1).transpose();
  sample_.eta_ddot = next.row(2).transpose();
}

}  // namespace wayguide
