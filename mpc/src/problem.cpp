#include "wayguide/mpc/problem.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace wayguide::mpc {
namespace {

constexpr double kInf = 1.0e20;  // Ipopt's "no bound" (nlp_*_bound_inf is 1e19)
constexpr double kTiltSmoothing = 1.0e-2;  // ε of √(‖a_xy‖² + ε²), m/s²: keeps the cone smooth at 0
constexpr double kMinDistance = 1.0e-9;

/// Position of component p (0: q, 1: q̇, 2: the lagged acceleration) of channel c in a stage's
/// state, and of its dynamics row: (q(4), q̇(4), a_x, a_y).
int lag_slot(int p, int c) { return p < 2 ? p * 4 + c : 8 + c; }

}  // namespace

double KeepOut::centre_distance(const Vector3& p) const {
  if (kind == Kind::Sphere) return (p - center).norm();
  return (p.head<2>() - center.head<2>()).norm();
}

MpcProblem::MpcProblem(int horizon, const DiscreteReducedModel& model,
                       const ReducedModelGains& gains, const MpcWeights& weights,
                       const MpcConstraints& constraints, double mass, double gravity,
                       std::vector<KeepOut> keep_outs)
    : N_(horizon),
      model_(model),
      weights_(weights),
      constraints_(constraints),
      mass_(mass),
      gravity_(gravity),
      keep_outs_(std::move(keep_outs)) {
  if (N_ < 1) {
    std::ostringstream msg;
    msg << "mpc.horizon must be >= 1, got " << N_;
    throw std::invalid_argument(msg.str());
  }
  K3_ = gains.stiffness.head<3>();
  K4_ = gains.damping.head<3>();
  // The weight is on the command's rate (u_k − u_{k−1})/h; divided by h twice, in this order,
  // it gives the per-stage weight exactly (0.25 s²/m² at h = 0.05 s is 100.0, bit for bit).
  for (int c = 0; c < 4; ++c) rate_[c] = weights_.command_rate[c] / model_.step / model_.step;
  tan_tilt_ = std::tan(constraints_.max_tilt);
  const int J = static_cast<int>(keep_outs_.size());
  nx_ = model_.state_size();
  S_ = 5 + nx_ + J;
  R_ = 5 + nx_ + J;
  n_ = N_ * S_;
  m_ = N_ * R_;
  data_.eta.assign(N_, Eigen::Vector4d::Zero());
  data_.eta_dot.assign(N_, Eigen::Vector4d::Zero());

  // Jacobian: the dynamics rows first (constant entries), stage by stage.
  const auto x_of = [&](int k, int i) { return k == 0 ? -1 : state_index(k) + i; };
  for (int k = 0; k < N_ && model_.has_lag(); ++k) {
    // (q, q̇, a) of the horizontal channels: component p of channel c sits at lag_slot(p, c).
    for (int p = 0; p < 3; ++p) {
      for (int c = 0; c < 4; ++c) {
        if (c >= 2 && p == 2) continue;
        const int row = k * R_ + lag_slot(p, c);
        jac_rows_.push_back(row);
        jac_cols_.push_back(state_index(k + 1) + lag_slot(p, c));
        jac_constant_.push_back(1.0);
        const int order = c < 2 ? 3 : 2;
        if (k > 0) {
          for (int q = 0; q < order; ++q) {
            jac_rows_.push_back(row);
            jac_cols_.push_back(x_of(k, lag_slot(q, c)));
            jac_constant_.push_back(c < 2 ? -model_.lag_channel[c].A(p, q)
                                          : -model_.channel[c].A(p, q));
          }
        }
        jac_rows_.push_back(row);
        jac_cols_.push_back(command_index(k) + c);
        jac_constant_.push_back(c < 2 ? -model_.lag_channel[c].B(p) : -model_.channel[c].B(p));
      }
    }
  }
  for (int k = 0; k < N_ && !model_.has_lag(); ++k) {
    for (int p = 0; p < 2; ++p) {
      for (int c = 0; c < 4; ++c) {
        const int row = k * R_ + p * 4 + c;
        const DiscreteChannel& ch = model_.channel[c];
        jac_rows_.push_back(row);
        jac_cols_.push_back(state_index(k + 1) + p * 4 + c);
        jac_constant_.push_back(1.0);
        if (k > 0) {
          jac_rows_.push_back(row);
          jac_cols_.push_back(x_of(k, c));
          jac_constant_.push_back(-ch.A(p, 0));
          jac_rows_.push_back(row);
          jac_cols_.push_back(x_of(k, 4 + c));
          jac_constant_.push_back(-ch.A(p, 1));
        }
        jac_rows_.push_back(row);
        jac_cols_.push_back(command_index(k) + c);
        jac_constant_.push_back(-ch.B(p));
      }
    }
  }
  dynamics_jac_entries_ = static_cast<int>(jac_rows_.size());

  // Inequality rows with their local variables and the dense groups of their Hessians.
  std::vector<std::vector<int>> groups;
  for (int k = 0; k < N_; ++k) {
    const int base = k * R_ + nx_;
    std::vector<int> acc_locals;  // (u_xyz, r_k, ṙ_k)
    acc_locals.reserve(9);
    for (int i = 0; i < 3; ++i) acc_locals.push_back(command_index(k) + i);
    for (int i = 0; i < 3; ++i) acc_locals.push_back(x_of(k, i));
    for (int i = 0; i < 3; ++i) acc_locals.push_back(x_of(k, 4 + i));
    const auto add_row = [&](RowType type, int offset, int keep_out, std::vector<int> locals,
                             const std::vector<std::vector<int>>& hess_groups) {
      Row r{type, k, keep_out, base + offset, std::move(locals), 0, {}, {}};
      for (const auto& g : hess_groups) {
        for (int a : g) {
          for (int b : g) {
            if (r.locals[a] < 0 || r.locals[b] < 0 || r.locals[a] < r.locals[b]) continue;
            r.hess_pairs.emplace_back(a, b);
          }
        }
      }
      rows_.push_back(std::move(r));
    };
    add_row(RowType::Tilt, 0, -1, acc_locals, {{0, 1, 3, 4, 6, 7}});
    add_row(RowType::Thrust, 1, -1, acc_locals, {{0, 3, 6}, {1, 4, 7}, {2, 5, 8}});
    add_row(RowType::VerticalThrust, 2, -1, {acc_locals[2], acc_locals[5], acc_locals[8]}, {});
    add_row(
        RowType::Offset, 3, -1,
        {acc_locals[0], acc_locals[1], acc_locals[2], acc_locals[3], acc_locals[4], acc_locals[5]},
        {{0, 3}, {1, 4}, {2, 5}});
    const int next = state_index(k + 1);
    add_row(RowType::Speed, 4, -1, {next + 4, next + 5, next + 6, speed_slack_index(k)},
            {{0}, {1}, {2}});
    for (int j = 0; j < J; ++j) {
      if (keep_outs_[j].kind == KeepOut::Kind::Sphere)
        add_row(RowType::KeepOut, 5 + j, j, {next, next + 1, next + 2, obstacle_slack_index(k, j)},
                {{0, 1, 2}});
      else
        add_row(RowType::KeepOut, 5 + j, j, {next, next + 1, obstacle_slack_index(k, j)}, {{0, 1}});
    }
  }
  for (Row& r : rows_) {
    r.jac_begin = static_cast<int>(jac_rows_.size());
    for (int g : r.locals) {
      if (g < 0) continue;
      jac_rows_.push_back(r.index);
      jac_cols_.push_back(g);
    }
  }

  // Hessian of the objective (constant), then the rows' entries.
  const auto add_objective = [&](int i, int j, double v) {
    objective_hessian_.emplace_back(add_hessian_entry(i, j), v);
  };
  for (int k = 1; k <= N_; ++k) {
    const double w = k == N_ ? weights_.terminal : 1.0;
    for (int c = 0; c < 4; ++c) {
      add_objective(state_index(k) + c, state_index(k) + c, 2.0 * w * weights_.tracking[c]);
      add_objective(state_index(k) + 4 + c, state_index(k) + 4 + c,
                    2.0 * w * weights_.rate_tracking[c]);
    }
  }
  for (int k = 0; k < N_; ++k) {
    for (int c = 0; c < 4; ++c) {
      const double r = rate_[c];
      const double diag = k + 1 < N_ ? 4.0 * r : 2.0 * r;  // u_k appears in two differences
      add_objective(command_index(k) + c, command_index(k) + c, diag);
      if (k > 0) add_objective(command_index(k) + c, command_index(k - 1) + c, -2.0 * r);
    }
  }
  for (Row& r : rows_) {
    for (const auto& [a, b] : r.hess_pairs)
      r.hess_pos.push_back(add_hessian_entry(r.locals[a], r.locals[b]));
  }
  hess_index_.clear();
}

int MpcProblem::add_hessian_entry(int i, int j) {
  if (i < j) std::swap(i, j);
  const auto key = std::make_pair(i, j);
  const auto it = hess_index_.find(key);
  if (it != hess_index_.end()) return it->second;
  const int pos = static_cast<int>(hess_rows_.size());
  hess_rows_.push_back(i);
  hess_cols_.push_back(j);
  hess_index_.emplace(key, pos);
  return pos;
}

void MpcProblem::set_data(const ProblemData& data) {
  if (static_cast<int>(data.eta.size()) != N_ || static_cast<int>(data.eta_dot.size()) != N_) {
    std::ostringstream msg;
    msg << "MpcProblem::set_data: the reference needs " << N_ << " stages, got " << data.eta.size()
        << " and " << data.eta_dot.size();
    throw std::invalid_argument(msg.str());
  }
  data_ = data;
}

void MpcProblem::variable_bounds(double* lower, double* upper) const {
  for (int i = 0; i < n_; ++i) {
    lower[i] = -kInf;
    upper[i] = kInf;
  }
  for (int k = 0; k < N_; ++k) {
    lower[speed_slack_index(k)] = 0.0;
    for (int j = 0; j < static_cast<int>(keep_outs_.size()); ++j)
      lower[obstacle_slack_index(k, j)] = 0.0;
  }
}

void MpcProblem::constraint_bounds(double* lower, double* upper) const {
  const double a_max_sq = std::pow(constraints_.max_thrust / mass_, 2);
  for (int k = 0; k < N_ && model_.has_lag(); ++k) {
    for (int p = 0; p < 3; ++p) {
      for (int c = 0; c < 4; ++c) {
        if (c >= 2 && p == 2) continue;
        double rhs = 0.0;
        if (c < 2) {
          const DiscreteLagChannel& ch = model_.lag_channel[c];
          rhs = ch.B(p) * data_.disturbance[c];
          if (k == 0)
            rhs += ch.A(p, 0) * data_.x0[c] + ch.A(p, 1) * data_.x0[4 + c] +
                   ch.A(p, 2) * data_.lag0[c];
        } else {
          const DiscreteChannel& ch = model_.channel[c];
          rhs = ch.B(p) * data_.disturbance[c];
          if (k == 0) rhs += ch.A(p, 0) * data_.x0[c] + ch.A(p, 1) * data_.x0[4 + c];
        }
        const int row = k * R_ + lag_slot(p, c);
        lower[row] = upper[row] = rhs;
      }
    }
  }
  for (int k = 0; k < N_ && !model_.has_lag(); ++k) {
    for (int p = 0; p < 2; ++p) {
      for (int c = 0; c < 4; ++c) {
        const DiscreteChannel& ch = model_.channel[c];
        double rhs = ch.B(p) * data_.disturbance[c];
        if (k == 0) rhs += ch.A(p, 0) * data_.x0[c] + ch.A(p, 1) * data_.x0[4 + c];
        const int row = k * R_ + p * 4 + c;
        lower[row] = upper[row] = rhs;
      }
    }
  }
  for (const Row& r : rows_) {
    double lo = -kInf;
    double hi = kInf;
    switch (r.type) {
      case RowType::Tilt:
        hi = 0.0;
        break;
      case RowType::Thrust:
        hi = a_max_sq;
        break;
      case RowType::VerticalThrust:
        lo = constraints_.min_thrust / mass_ - gravity_;
        break;
      case RowType::Offset:
        hi = constraints_.max_command_offset * constraints_.max_command_offset;
        break;
      case RowType::Speed:
        hi = constraints_.max_speed * constraints_.max_speed;
        break;
      case RowType::KeepOut:
        lo = keep_outs_[r.keep_out].radius;
        break;
    }
    lower[r.index] = lo;
    upper[r.index] = hi;
  }
}

State8 MpcProblem::state(const double* z, int k) const {
  if (k == 0) return data_.x0;
  return Eigen::Map<const State8>(z + state_index(k));
}

Eigen::Vector4d MpcProblem::command(const double* z, int k) const {
  return Eigen::Map<const Eigen::Vector4d>(z + command_index(k));
}

Vector3 MpcProblem::commanded_acceleration(const double* z, int k) const {
  const State8 x = state(z, k);
  const Eigen::Vector4d u = command(z, k);
  return K3_.cwiseProduct(u.head<3>() - x.head<3>()) - K4_.cwiseProduct(x.segment<3>(4));
}

void MpcProblem::gather(const Row& r, const double* z, double* w) const {
  const int L = static_cast<int>(r.locals.size());
  for (int a = 0; a < L; ++a) {
    if (r.locals[a] >= 0) {
      w[a] = z[r.locals[a]];
      continue;
    }
    // A parameter: only the stage-0 state appears as one. Locals (u, r, ṙ) or (u, r).
    const int slot = r.type == RowType::VerticalThrust ? 2 + 3 * a : a;
    w[a] = slot < 6 ? data_.x0[slot - 3] : data_.x0[slot - 6 + 4];
  }
}

double MpcProblem::evaluate(const Row& r, const double* w, double* grad, double* hess) const {
  const int L = static_cast<int>(r.locals.size());
  if (grad) std::fill(grad, grad + L, 0.0);
  if (hess) std::fill(hess, hess + L * L, 0.0);
  const auto H = [&](int a, int b) -> double& { return hess[a * L + b]; };
  switch (r.type) {
    case RowType::Tilt:
    case RowType::Thrust: {
      // a_i = K3_i (u_i − r_i) − K4_i ṙ_i; locals (u0..2, r0..2, v0..2); ∂a_i/∂· = (K3, −K3, −K4).
      double a[3];
      for (int i = 0; i < 3; ++i) a[i] = K3_[i] * (w[i] - w[3 + i]) - K4_[i] * w[6 + i];
      const auto da = [&](int i) { return Eigen::Vector3d(K3_[i], -K3_[i], -K4_[i]); };
      if (r.type == RowType::Tilt) {
        const double s = std::sqrt(a[0] * a[0] + a[1] * a[1] + kTiltSmoothing * kTiltSmoothing);
        const double value = s - tan_tilt_ * (gravity_ + a[2]);
        const double ga[3] = {a[0] / s, a[1] / s, -tan_tilt_};
        if (grad) {
          for (int i = 0; i < 3; ++i) {
            const Eigen::Vector3d d = da(i);
            for (int t = 0; t < 3; ++t) grad[3 * t + i] += ga[i] * d[t];
          }
        }
        if (hess) {
          for (int i = 0; i < 2; ++i) {
            for (int j = 0; j < 2; ++j) {
              const double hij = ((i == j ? 1.0 : 0.0) - a[i] * a[j] / (s * s)) / s;
              const Eigen::Vector3d di = da(i), dj = da(j);
              for (int t = 0; t < 3; ++t)
                for (int q = 0; q < 3; ++q) H(3 * t + i, 3 * q + j) += hij * di[t] * dj[q];
            }
          }
        }
        return value;
      }
      const double b[3] = {a[0], a[1], a[2] + gravity_};
      if (grad) {
        for (int i = 0; i < 3; ++i) {
          const Eigen::Vector3d d = da(i);
          for (int t = 0; t < 3; ++t) grad[3 * t + i] += 2.0 * b[i] * d[t];
        }
      }
      if (hess) {
        for (int i = 0; i < 3; ++i) {
          const Eigen::Vector3d d = da(i);
          for (int t = 0; t < 3; ++t)
            for (int q = 0; q < 3; ++q) H(3 * t + i, 3 * q + i) += 2.0 * d[t] * d[q];
        }
      }
      return b[0] * b[0] + b[1] * b[1] + b[2] * b[2];
    }
    case RowType::VerticalThrust: {
      // locals (u_z, r_z, ṙ_z)
      if (grad) {
        grad[0] = K3_[2];
        grad[1] = -K3_[2];
        grad[2] = -K4_[2];
      }
      return K3_[2] * (w[0] - w[1]) - K4_[2] * w[2];
    }
    case RowType::Offset: {
      double value = 0.0;
      for (int i = 0; i < 3; ++i) {
        const double e = w[i] - w[3 + i];
        value += e * e;
        if (grad) {
          grad[i] = 2.0 * e;
          grad[3 + i] = -2.0 * e;
        }
        if (hess) {
          H(i, i) = 2.0;
          H(3 + i, 3 + i) = 2.0;
          H(i, 3 + i) = H(3 + i, i) = -2.0;
        }
      }
      return value;
    }
    case RowType::Speed: {
      double value = -w[3];
      for (int i = 0; i < 3; ++i) {
        value += w[i] * w[i];
        if (grad) grad[i] = 2.0 * w[i];
        if (hess) H(i, i) = 2.0;
      }
      if (grad) grad[3] = -1.0;
      return value;
    }
    case RowType::KeepOut: {
      const KeepOut& o = keep_outs_[r.keep_out];
      const int dims = o.kind == KeepOut::Kind::Sphere ? 3 : 2;
      double e[3];
      double rho2 = 0.0;
      for (int i = 0; i < dims; ++i) {
        e[i] = w[i] - o.center[i];
        rho2 += e[i] * e[i];
      }
      const double rho = std::max(std::sqrt(rho2), kMinDistance);
      if (grad) {
        for (int i = 0; i < dims; ++i) grad[i] = e[i] / rho;
        grad[dims] = 1.0;
      }
      if (hess) {
        for (int i = 0; i < dims; ++i)
          for (int j = 0; j < dims; ++j)
            H(i, j) = ((i == j ? 1.0 : 0.0) - e[i] * e[j] / (rho * rho)) / rho;
      }
      return rho + w[dims];
    }
  }
  return 0.0;
}

double MpcProblem::objective(const double* z) const {
  double f = 0.0;
  for (int k = 1; k <= N_; ++k) {
    const double w = k == N_ ? weights_.terminal : 1.0;
    const double* x = z + state_index(k);
    for (int c = 0; c < 4; ++c) {
      const double eq = x[c] - data_.eta[k - 1][c];
      const double ev = x[4 + c] - data_.eta_dot[k - 1][c];
      f += w * (weights_.tracking[c] * eq * eq + weights_.rate_tracking[c] * ev * ev);
    }
  }
  for (int k = 0; k < N_; ++k) {
    const double* u = z + command_index(k);
    const double* up = k == 0 ? data_.previous_command.data() : z + command_index(k - 1);
    for (int c = 0; c < 4; ++c) f += rate_[c] * (u[c] - up[c]) * (u[c] - up[c]);
    f += weights_.speed_slack * z[speed_slack_index(k)];
    for (int j = 0; j < static_cast<int>(keep_outs_.size()); ++j)
      f += weights_.obstacle_slack * z[obstacle_slack_index(k, j)];
  }
  return f;
}

void MpcProblem::gradient(const double* z, double* grad) const {
  std::fill(grad, grad + n_, 0.0);
  for (int k = 1; k <= N_; ++k) {
    const double w = k == N_ ? weights_.terminal : 1.0;
    const int xi = state_index(k);
    for (int c = 0; c < 4; ++c) {
      grad[xi + c] = 2.0 * w * weights_.tracking[c] * (z[xi + c] - data_.eta[k - 1][c]);
      grad[xi + 4 + c] =
          2.0 * w * weights_.rate_tracking[c] * (z[xi + 4 + c] - data_.eta_dot[k - 1][c]);
    }
  }
  for (int k = 0; k < N_; ++k) {
    const int ui = command_index(k);
    const double* up = k == 0 ? data_.previous_command.data() : z + command_index(k - 1);
    for (int c = 0; c < 4; ++c) {
      const double g = 2.0 * rate_[c] * (z[ui + c] - up[c]);
      grad[ui + c] += g;
      if (k > 0) grad[command_index(k - 1) + c] -= g;
    }
    grad[speed_slack_index(k)] = weights_.speed_slack;
    for (int j = 0; j < static_cast<int>(keep_outs_.size()); ++j)
      grad[obstacle_slack_index(k, j)] = weights_.obstacle_slack;
  }
}

void MpcProblem::constraints(const double* z, double* g) const {
  for (int k = 0; k < N_ && model_.has_lag(); ++k) {
    const double* xn = z + state_index(k + 1);
    const double* u = z + command_index(k);
    for (int p = 0; p < 3; ++p) {
      for (int c = 0; c < 4; ++c) {
        if (c >= 2 && p == 2) continue;
        const int order = c < 2 ? 3 : 2;
        const double b = c < 2 ? model_.lag_channel[c].B(p) : model_.channel[c].B(p);
        double v = xn[lag_slot(p, c)] - b * u[c];
        if (k > 0) {
          const double* x = z + state_index(k);
          for (int q = 0; q < order; ++q) {
            const double a = c < 2 ? model_.lag_channel[c].A(p, q) : model_.channel[c].A(p, q);
            v -= a * x[lag_slot(q, c)];
          }
        }
        g[k * R_ + lag_slot(p, c)] = v;
      }
    }
  }
  for (int k = 0; k < N_ && !model_.has_lag(); ++k) {
    const double* xn = z + state_index(k + 1);
    const double* u = z + command_index(k);
    for (int p = 0; p < 2; ++p) {
      for (int c = 0; c < 4; ++c) {
        const DiscreteChannel& ch = model_.channel[c];
        double v = xn[p * 4 + c] - ch.B(p) * u[c];
        if (k > 0) {
          const double* x = z + state_index(k);
          v -= ch.A(p, 0) * x[c] + ch.A(p, 1) * x[4 + c];
        }
        g[k * R_ + p * 4 + c] = v;
      }
    }
  }
  double w[9];
  for (const Row& r : rows_) {
    gather(r, z, w);
    g[r.index] = evaluate(r, w, nullptr, nullptr);
  }
}

void MpcProblem::jacobian(const double* z, double* values) const {
  std::copy(jac_constant_.begin(), jac_constant_.end(), values);
  double w[9], grad[9];
  for (const Row& r : rows_) {
    gather(r, z, w);
    evaluate(r, w, grad, nullptr);
    int pos = r.jac_begin;
    for (std::size_t a = 0; a < r.locals.size(); ++a)
      if (r.locals[a] >= 0) values[pos++] = grad[a];
  }
}

void MpcProblem::hessian(const double* z, double obj_factor, const double* lambda,
                         double* values) const {
  std::fill(values, values + hess_rows_.size(), 0.0);
  for (const auto& [pos, v] : objective_hessian_) values[pos] += obj_factor * v;
  double w[9], hess[81];
  for (const Row& r : rows_) {
    if (r.hess_pairs.empty() || lambda[r.index] == 0.0) continue;
    gather(r, z, w);
    evaluate(r, w, nullptr, hess);
    const int L = static_cast<int>(r.locals.size());
    for (std::size_t e = 0; e < r.hess_pairs.size(); ++e) {
      const auto [a, b] = r.hess_pairs[e];
      values[r.hess_pos[e]] += lambda[r.index] * hess[a * L + b];
    }
  }
}

Eigen::VectorXd MpcProblem::primal_from_commands(
    const std::vector<Eigen::Vector4d>& commands) const {
  if (static_cast<int>(commands.size()) != N_)
    throw std::invalid_argument("MpcProblem::primal_from_commands needs one command per stage");
  Eigen::VectorXd z = Eigen::VectorXd::Zero(n_);
  if (model_.has_lag()) {
    Eigen::VectorXd x(nx_);
    x << data_.x0, data_.lag0;
    for (int k = 0; k < N_; ++k) {
      z.segment<4>(command_index(k)) = commands[k];
      x = model_.propagate_full(x, commands[k], data_.disturbance);
      z.segment(state_index(k + 1), nx_) = x;
    }
  } else {
    State8 x = data_.x0;
    for (int k = 0; k < N_; ++k) {
      z.segment<4>(command_index(k)) = commands[k];
      x = model_.propagate(x, commands[k], data_.disturbance);
      z.segment<8>(state_index(k + 1)) = x;
    }
  }
  // Slacks at the smallest feasible value (plus a little, to sit inside their bound).
  double w[9];
  for (const Row& r : rows_) {
    if (r.type != RowType::Speed && r.type != RowType::KeepOut) continue;
    const int slack = r.locals.back();
    z[slack] = 0.0;
    gather(r, z.data(), w);
    const double g = evaluate(r, w, nullptr, nullptr);
    const double violation = r.type == RowType::Speed
                                 ? g - constraints_.max_speed * constraints_.max_speed
                                 : keep_outs_[r.keep_out].radius - g;
    z[slack] = std::max(violation, 0.0) + 1.0e-4;
  }
  return z;
}

}  // namespace wayguide::mpc
