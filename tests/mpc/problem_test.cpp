#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>

#include "ipopt_solver.hpp"
#include "wayguide/mpc/problem.hpp"

namespace wayguide::mpc {
namespace {

/// A small problem with every kind of row: a sphere and a cylinder keep-out, a disturbance,
/// and data at a point away from every singularity.
struct Fixture {
  MpcParams params;
  std::unique_ptr<MpcProblem> problem;
  Eigen::VectorXd z;
  std::mt19937 rng{7};

  explicit Fixture(bool attitude_lag = false) {
    params.horizon = 5;
    params.constraints.max_tilt = 0.3;
    // Moderate penalties keep the objective O(100), so that the forward differences of Ipopt's
    // checker are not swamped by round-off.
    params.weights.speed_slack = 2.0;
    params.weights.obstacle_slack = 3.0;
    params.weights.tracking << 1.0, 2.0, 1.5, 0.5;
    params.weights.rate_tracking << 0.2, 0.1, 0.3, 0.05;
    // Per second; per stage at h = 0.05 s these are 1, 0.5, 2 and 0.3.
    params.weights.command_rate << 1.0, 0.5, 2.0, 0.3;
    params.weights.command_rate *= params.step * params.step;
    params.weights.terminal = 2.0;
    std::vector<KeepOut> keep_outs = {{KeepOut::Kind::Sphere, Vector3(2.0, 0.5, 1.0), 0.4},
                                      {KeepOut::Kind::Cylinder, Vector3(-1.0, 1.5, 0.0), 0.3}};
    ReducedModelGains g;
    g.stiffness << 3.0, 2.0, 4.0, 3.0;
    g.damping << 4.5, 3.5, 5.0, 4.5;
    const DiscreteReducedModel model =
        attitude_lag ? DiscreteReducedModel::zero_order_hold_with_lag(g, params.step, 0.25)
                     : DiscreteReducedModel::zero_order_hold(g, params.step);
    problem = std::make_unique<MpcProblem>(params.horizon, model, g, params.weights,
                                           params.constraints, 1.2, 9.81, keep_outs);
    std::uniform_real_distribution<double> uni(-1.0, 1.0);
    ProblemData data;
    for (int i = 0; i < 8; ++i) data.x0[i] = 0.5 * uni(rng);
    data.previous_command = Eigen::Vector4d(uni(rng), uni(rng), uni(rng), uni(rng));
    data.disturbance = Eigen::Vector4d(0.05, -0.02, 0.01, 0.1);
    data.lag0 = Eigen::Vector2d(0.4 * uni(rng), 0.4 * uni(rng));
    for (int k = 0; k < params.horizon; ++k) {
      data.eta.push_back(Eigen::Vector4d(uni(rng), uni(rng), 1.0 + uni(rng), uni(rng)));
      data.eta_dot.push_back(0.3 * Eigen::Vector4d(uni(rng), uni(rng), uni(rng), uni(rng)));
    }
    problem->set_data(data);
    z.resize(problem->num_variables());
    for (int i = 0; i < z.size(); ++i) z[i] = uni(rng);
    for (int k = 0; k < params.horizon; ++k) {
      z[problem->speed_slack_index(k)] = 0.3 + 0.1 * uni(rng);
      z[problem->obstacle_slack_index(k, 0)] = 0.2;
      z[problem->obstacle_slack_index(k, 1)] = 0.1;
    }
  }

  Eigen::VectorXd constraints(const Eigen::VectorXd& x) const {
    Eigen::VectorXd g(problem->num_constraints());
    problem->constraints(x.data(), g.data());
    return g;
  }
  Eigen::MatrixXd dense_jacobian(const Eigen::VectorXd& x) const {
    std::vector<double> v(problem->jacobian_nonzeros());
    problem->jacobian(x.data(), v.data());
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(problem->num_constraints(), problem->num_variables());
    for (std::size_t e = 0; e < v.size(); ++e)
      J(problem->jacobian_rows()[e], problem->jacobian_cols()[e]) += v[e];
    return J;
  }
  Eigen::VectorXd lagrangian_gradient(const Eigen::VectorXd& x, double sigma,
                                      const Eigen::VectorXd& lambda) const {
    Eigen::VectorXd grad(problem->num_variables());
    problem->gradient(x.data(), grad.data());
    return sigma * grad + dense_jacobian(x).transpose() * lambda;
  }
};

void expect_gradient_matches_finite_differences(const Fixture& f) {
  Eigen::VectorXd grad(f.problem->num_variables());
  f.problem->gradient(f.z.data(), grad.data());
  const double h = 1e-6;
  for (int i = 0; i < f.z.size(); ++i) {
    Eigen::VectorXd zp = f.z, zm = f.z;
    zp[i] += h;
    zm[i] -= h;
    const double fd = (f.problem->objective(zp.data()) - f.problem->objective(zm.data())) / (2 * h);
    EXPECT_NEAR(grad[i], fd, 1e-5 * (1.0 + std::abs(fd))) << "variable " << i;
  }
}

TEST(MpcProblem, GradientMatchesFiniteDifferences) {
  expect_gradient_matches_finite_differences(Fixture{});
}

TEST(MpcProblem, GradientMatchesFiniteDifferencesWithTheAttitudeLag) {
  expect_gradient_matches_finite_differences(Fixture{true});
}

void expect_jacobian_matches_finite_differences(const Fixture& f) {
  const Eigen::MatrixXd J = f.dense_jacobian(f.z);
  const double h = 1e-6;
  for (int i = 0; i < f.z.size(); ++i) {
    Eigen::VectorXd zp = f.z, zm = f.z;
    zp[i] += h;
    zm[i] -= h;
    const Eigen::VectorXd fd = (f.constraints(zp) - f.constraints(zm)) / (2 * h);
    EXPECT_LT((J.col(i) - fd).cwiseAbs().maxCoeff(), 1e-6 * (1.0 + fd.cwiseAbs().maxCoeff()))
        << "variable " << i;
  }
}

TEST(MpcProblem, JacobianMatchesFiniteDifferences) {
  expect_jacobian_matches_finite_differences(Fixture{});
}

TEST(MpcProblem, JacobianMatchesFiniteDifferencesWithTheAttitudeLag) {
  expect_jacobian_matches_finite_differences(Fixture{true});
}

void expect_hessian_matches_finite_differences(Fixture& f) {
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  Eigen::VectorXd lambda(f.problem->num_constraints());
  for (int i = 0; i < lambda.size(); ++i) lambda[i] = uni(f.rng);
  const double sigma = 0.7;
  std::vector<double> v(f.problem->hessian_nonzeros());
  f.problem->hessian(f.z.data(), sigma, lambda.data(), v.data());
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(f.z.size(), f.z.size());
  for (std::size_t e = 0; e < v.size(); ++e) {
    const int r = f.problem->hessian_rows()[e], c = f.problem->hessian_cols()[e];
    H(r, c) += v[e];
    if (r != c) H(c, r) += v[e];
  }
  const double h = 1e-6;
  for (int i = 0; i < f.z.size(); ++i) {
    Eigen::VectorXd zp = f.z, zm = f.z;
    zp[i] += h;
    zm[i] -= h;
    const Eigen::VectorXd fd =
        (f.lagrangian_gradient(zp, sigma, lambda) - f.lagrangian_gradient(zm, sigma, lambda)) /
        (2 * h);
    EXPECT_LT((H.col(i) - fd).cwiseAbs().maxCoeff(), 1e-5 * (1.0 + fd.cwiseAbs().maxCoeff()))
        << "variable " << i;
  }
}

TEST(MpcProblem, HessianOfLagrangianMatchesFiniteDifferences) {
  Fixture f;
  expect_hessian_matches_finite_differences(f);
}

TEST(MpcProblem, HessianOfLagrangianMatchesFiniteDifferencesWithTheAttitudeLag) {
  Fixture f(true);
  expect_hessian_matches_finite_differences(f);
}

TEST(MpcProblem, CommandRateWeightIsPerSecond) {
  // At h = 0.05 s the defaults are 100 and 20 per stage exactly (the paper flight's numbers
  // depend on it), and halving the step quadruples the weight on a step of the command.
  const MpcParams p;
  const ReducedModelGains g;
  const auto problem_at = [&](double h) {
    return MpcProblem(p.horizon, DiscreteReducedModel::zero_order_hold(g, h), g, p.weights,
                      p.constraints, 1.0, 9.81, {});
  };
  const MpcProblem standard = problem_at(0.05);
  EXPECT_EQ(standard.command_rate_per_stage(), Eigen::Vector4d(100.0, 100.0, 100.0, 20.0));
  EXPECT_EQ(MpcProblem(p.horizon, DiscreteReducedModel::zero_order_hold(g, 0.05), g,
                       MpcParams::offset_free().weights, p.constraints, 1.0, 9.81, {})
                .command_rate_per_stage(),
            Eigen::Vector4d(400.0, 400.0, 400.0, 20.0));
  const MpcProblem fine = problem_at(0.025);
  for (int c = 0; c < 4; ++c)
    EXPECT_NEAR(fine.command_rate_per_stage()[c], 4.0 * standard.command_rate_per_stage()[c], 1e-9);
  // A ramp of the command at the same rate in m/s costs the same per stage at either step, as
  // the tracking terms do.
  const auto ramp_cost = [&](const MpcProblem& problem, double h) {
    ProblemData data;
    data.eta.assign(problem.horizon(), Eigen::Vector4d::Zero());
    data.eta_dot.assign(problem.horizon(), Eigen::Vector4d::Zero());
    MpcProblem copy = problem;
    copy.set_data(data);
    std::vector<Eigen::Vector4d> commands;
    for (int k = 0; k < problem.horizon(); ++k)
      commands.push_back(Eigen::Vector4d(0.2 * h * (k + 1), 0.0, 0.0, 0.0));
    Eigen::VectorXd z = copy.primal_from_commands(commands);
    const double with_rate = copy.objective(z.data());
    for (int k = 0; k < problem.horizon(); ++k) z[copy.command_index(k)] = 0.0;
    // Only the command-rate term depends on the commands once the states are fixed.
    return with_rate - copy.objective(z.data());
  };
  const double expected = p.horizon * p.weights.command_rate[0] * 0.2 * 0.2;
  EXPECT_NEAR(ramp_cost(standard, 0.05), expected, 1e-9 * expected);
  EXPECT_NEAR(ramp_cost(fine, 0.025), expected, 1e-9 * expected);
}

TEST(MpcProblem, HessianStructureIsLowerTriangularWithoutDuplicates) {
  Fixture f;
  std::set<std::pair<int, int>> seen;
  for (int e = 0; e < f.problem->hessian_nonzeros(); ++e) {
    const int r = f.problem->hessian_rows()[e], c = f.problem->hessian_cols()[e];
    EXPECT_GE(r, c);
    EXPECT_TRUE(seen.insert({r, c}).second) << "duplicate entry (" << r << ", " << c << ")";
  }
}

void expect_primal_from_commands_feasible(const Fixture& f) {
  std::vector<Eigen::Vector4d> commands(f.params.horizon, Eigen::Vector4d(0.3, -0.2, 1.0, 0.1));
  const Eigen::VectorXd z = f.problem->primal_from_commands(commands);
  const Eigen::VectorXd g = f.constraints(z);
  Eigen::VectorXd lo(g.size()), hi(g.size());
  f.problem->constraint_bounds(lo.data(), hi.data());
  const int R = f.problem->rows_per_stage();
  const int nx = f.problem->state_size();
  for (int k = 0; k < f.params.horizon; ++k) {
    for (int r = 0; r < nx; ++r) EXPECT_NEAR(g[k * R + r], lo[k * R + r], 1e-12);
    EXPECT_LE(g[k * R + nx + 4], hi[k * R + nx + 4]);  // speed, after its slack
    EXPECT_GE(g[k * R + nx + 5], lo[k * R + nx + 5]);  // sphere keep-out, after its slack
    EXPECT_GE(g[k * R + nx + 6], lo[k * R + nx + 6]);  // cylinder keep-out
  }
}

TEST(MpcProblem, PrimalFromCommandsSatisfiesTheDynamicsAndSlackRows) {
  expect_primal_from_commands_feasible(Fixture{});
}

TEST(MpcProblem, PrimalFromCommandsSatisfiesTheDynamicsWithTheAttitudeLag) {
  const Fixture f(true);
  EXPECT_EQ(f.problem->state_size(), 10);
  EXPECT_EQ(f.problem->rows_per_stage(), 10 + 5 + 2);
  expect_primal_from_commands_feasible(f);
}

TEST(MpcProblem, TiltRowIsNegativeExactlyInsideTheCone) {
  Fixture f;
  // Stage 0: a = K3 (u − r0) − K4 ṙ0 with r0, ṙ0 the data's x0. Pick u to give a chosen a.
  const ProblemData& d = f.problem->data();
  const auto row_at = [&](const Vector3& a) {
    Eigen::VectorXd z = f.z;
    for (int i = 0; i < 3; ++i) {
      const double k3 = i == 1 ? 2.0 : (i == 2 ? 4.0 : 3.0);
      const double k4 = i == 1 ? 3.5 : (i == 2 ? 5.0 : 4.5);
      z[f.problem->command_index(0) + i] = d.x0[i] + (a[i] + k4 * d.x0[4 + i]) / k3;
    }
    EXPECT_LT((f.problem->commanded_acceleration(z.data(), 0) - a).norm(), 1e-12);
    return f.constraints(z)[8];
  };
  const double limit = 9.81 * std::tan(0.3);
  EXPECT_LT(row_at(Vector3(0.95 * limit, 0.0, 0.0)), 0.0);
  EXPECT_GT(row_at(Vector3(0.0, 1.05 * limit, 0.0)), 0.0);
}

TEST(IpoptDerivativeChecker, FindsNoErrorsInTheExactDerivatives) {
  Fixture f;
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() /
      ("wayguide_mpc_derivative_check_" +
       std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + ".txt");
  MpcSolverOptions options;
  options.derivative_test = "second-order";
  options.output_file = file.string();
  options.max_iterations = 1;
  options.max_cpu_time = 100.0;
  detail::IpoptSolver solver(options);
  detail::PrimalDual start, solution;
  start.z = f.z;
  solver.solve(*f.problem, start, solution);
  std::ifstream in(file);
  ASSERT_TRUE(in.good()) << "Ipopt wrote no output to " << file;
  std::stringstream text;
  text << in.rdbuf();
  std::filesystem::remove(file);
  EXPECT_NE(text.str().find("Starting derivative checker"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("No errors detected by derivative checker"), std::string::npos)
      << text.str().substr(0, 4000);
}

}  // namespace
}  // namespace wayguide::mpc
