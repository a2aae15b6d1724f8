// The disturbance library's new members and the measurement model.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "wayguide/scenario/disturbance_registry.hpp"
#include "wayguide/scenario/scenario.hpp"
#include "wayguide/sim/disturbances.hpp"
#include "wayguide/sim/measurement.hpp"
#include "wayguide/sim/wind.hpp"

namespace wayguide {
namespace {

double mean_of(const std::vector<double>& x) {
  return std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(x.size());
}

// Sample autocovariance at `lag` samples.
double autocovariance(const std::vector<double>& x, std::size_t lag) {
  const double m = mean_of(x);
  double s = 0.0;
  for (std::size_t i = 0; i + lag < x.size(); ++i) s += (x[i] - m) * (x[i + lag] - m);
  return s / static_cast<double>(x.size() - lag);
}

TEST(DrydenParams, FollowsMilF8785cAtTenFeet) {
  DrydenParams p;
  p.w20 = wind_speed_at_20ft(TurbulenceLevel::Moderate);  // 30 kt
  p.altitude = 1.0;                                       // clamped to 10 ft
  const Vector3 L = p.length_scales();
  const Vector3 s = p.intensities();
  EXPECT_NEAR(L[2], 3.048, 1e-9);                                   // L_w = h
  EXPECT_NEAR(L[0], 3.048 / std::pow(0.177 + 0.00823, 1.2), 1e-9);  // L_u = h/(0.177+0.000823h)^1.2
  EXPECT_NEAR(s[2], 0.1 * 30 * 0.514444, 1e-9);                     // σ_w = 0.1 W20
  EXPECT_NEAR(s[0] / s[2], 1.0 / std::pow(0.177 + 0.00823, 0.4), 1e-9);
}

TEST(DrydenWind, SampleStatisticsMatchTheSpectrum) {
  DrydenParams p;
  p.w20 = wind_speed_at_20ft(TurbulenceLevel::Severe);
  p.altitude = 10.0;
  p.airspeed = 20.0;
  p.sample_time = 0.02;
  DrydenWind wind(p, DragParams{});
  const Vector3 L = p.length_scales();
  const Vector3 sigma = p.intensities();
  // Average over seeds so that the tolerance can be tight without the test being flaky.
  const double duration = 3000.0;
  const int seeds = 4;
  Vector3 var = Vector3::Zero();
  Eigen::Matrix<double, 3, 3> acov = Eigen::Matrix<double, 3, 3>::Zero();  // (axis, lag index)
  const double lag_time[3] = {0.5, 1.0, 2.0};                              // in units of L/V
  for (int seed = 1; seed <= seeds; ++seed) {
    wind.reset(static_cast<std::uint64_t>(seed), duration);
    for (int a = 0; a < 3; ++a) {
      std::vector<double> x;
      for (const Vector3& g : wind.gust_samples()) x.push_back(g[a]);
      var[a] += autocovariance(x, 0) / seeds;
      for (int j = 0; j < 3; ++j) {
        const auto lag =
            static_cast<std::size_t>(std::lround(lag_time[j] * L[a] / p.airspeed / p.sample_time));
        acov(a, j) += autocovariance(x, lag) / seeds;
      }
    }
  }
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(var[a] / (sigma[a] * sigma[a]), 1.0, 0.08) << "axis " << a;
    for (int j = 0; j < 3; ++j) {
      const auto lag =
          static_cast<std::size_t>(std::lround(lag_time[j] * L[a] / p.airspeed / p.sample_time));
      const double tau = static_cast<double>(lag) * p.sample_time;
      const double expected =
          a == 0 ? dryden_longitudinal_autocorrelation(tau, sigma[a], L[a], p.airspeed)
                 : dryden_transverse_autocorrelation(tau, sigma[a], L[a], p.airspeed);
      EXPECT_NEAR(acov(a, j) / (sigma[a] * sigma[a]), expected / (sigma[a] * sigma[a]), 0.06)
          << "axis " << a << ", lag " << tau << " s";
    }
  }
}

TEST(DrydenSpectra, IntegrateToTheVariance) {
  // ∫₀^∞ Φ dω = σ², by the trapezoid rule on a fine logarithmic grid.
  for (int transverse = 0; transverse < 2; ++transverse) {
    double total = 0.0, prev_w = 0.0,
           prev_f = transverse ? dryden_transverse_psd(0, 2.0, 20.0, 5.0)
                               : dryden_longitudinal_psd(0, 2.0, 20.0, 5.0);
    for (double w = 1e-5; w < 1e5; w *= 1.001) {
      const double f = transverse ? dryden_transverse_psd(w, 2.0, 20.0, 5.0)
                                  : dryden_longitudinal_psd(w, 2.0, 20.0, 5.0);
      total += 0.5 * (f + prev_f) * (w - prev_w);
      prev_w = w;
      prev_f = f;
    }
    EXPECT_NEAR(total, 4.0, 0.01) << (transverse ? "transverse" : "longitudinal");
  }
}

TEST(DrydenWind, SameSeedSameGustsOtherSeedOther) {
  DrydenParams p;
  DrydenWind a(p, DragParams{}), b(p, DragParams{});
  a.reset(7, 10.0);
  b.reset(7, 10.0);
  EXPECT_EQ(a.wind_g(3.333), b.wind_g(3.333));
  b.reset(8, 10.0);
  EXPECT_NE(a.wind_g(3.333), b.wind_g(3.333));
}

// A sample_time of 1e-300 s once made the gust count overflow its conversion (a bad_alloc, or a
// series too short to cover the flight, flown silently); now refused before any allocation.
TEST(DrydenWind, ASampleTimeThatWouldNeedMoreThanTenMillionSamplesIsRefused) {
  DrydenParams p;
  DragParams drag;
  for (const double dt : {1e-300, 1e-7}) {
    p.sample_time = dt;
    DrydenWind wind(p, drag);
    try {
      wind.reset(1, 5.0);
      ADD_FAILURE() << dt << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("needs more than 10^7 gust samples"), std::string::npos)
          << e.what();
    }
  }
  p.sample_time = 1e-5;
  DrydenWind fine(p, drag);
  fine.reset(1, 5.0);  // 5·10^5 samples: within the bound
  EXPECT_TRUE(std::isfinite(fine.wind_g(4.9).x()));
}

TEST(DrydenWind, PushesTheVehicleDownwindThroughQuadraticDrag) {
  DrydenParams p;
  p.w20 = 0.0;  // mean wind only
  p.mean_wind_g = Vector3(4.0, 0.0, 0.0);
  DragParams drag;
  DrydenWind wind(p, drag);
  wind.reset(1, 5.0);
  PlantState s;
  const Wrench w = wind.wrench(1.0, s);
  EXPECT_NEAR(w.force_g.x(), 0.5 * 1.225 * 0.01 * 16.0, 1e-12);
  EXPECT_DOUBLE_EQ(w.force_g.y(), 0.0);
  s.v_g = Vector3(4.0, 0.0, 0.0);  // moving with the air: no drag
  EXPECT_NEAR(wind.wrench(1.0, s).force_g.norm(), 0.0, 1e-12);
}

TEST(SumOfSines, DrawsPhasesFromTheSeedOnly) {
  SineComponent c;
  c.amplitude = Vector3(0.2, 0.2, 0.2);
  SumOfSines a({c}, {}, true), b({c}, {}, true);
  a.reset(3, 40.0);
  b.reset(3, 40.0);
  EXPECT_EQ(a.force()[0].phase, b.force()[0].phase);
  b.reset(4, 40.0);
  EXPECT_NE(a.force()[0].phase, b.force()[0].phase);
  for (int i = 0; i < 3; ++i) {
    EXPECT_GE(a.force()[0].phase[i], 0.0);
    EXPECT_LT(a.force()[0].phase[i], 2 * M_PI);
  }
  SumOfSines fixed({c}, {}, false);
  fixed.reset(3, 40.0);
  EXPECT_NEAR(fixed.wrench(M_PI / 2, PlantState{}).force_g.x(), 0.2, 1e-12);
}

// A Wiener process sampled: zero at its start, increments of variance q² Δ, independent, the
// same for the same seed, continuous in between.
TEST(RandomWalk, IncrementsHaveTheirVarianceAndFollowTheSeed) {
  RandomWalkParams p;
  p.force_intensity = Vector3(0.05, 0.1, 0.0);
  p.torque_intensity = Vector3(0.0, 0.0, 0.002);
  p.sample_time = 0.1;
  RandomWalkDisturbance w(p), same(p), other(p);
  w.reset(7, 2000.0);
  same.reset(7, 2000.0);
  other.reset(8, 2000.0);
  EXPECT_EQ(w.wrench(0.0, PlantState{}).force_g, Vector3::Zero());
  std::vector<double> dx, dy;
  for (int k = 0; k < 20000; ++k) {
    const double t = 0.1 * k;
    const Wrench a = w.wrench(t, PlantState{}), b = w.wrench(t + 0.1, PlantState{});
    ASSERT_EQ(a.force_g, same.wrench(t, PlantState{}).force_g);
    dx.push_back(b.force_g.x() - a.force_g.x());
    dy.push_back(b.force_g.y() - a.force_g.y());
    ASSERT_EQ(b.force_g.z(), 0.0);  // no intensity, no walk
  }
  EXPECT_NE(w.wrench(50.0, PlantState{}).force_g, other.wrench(50.0, PlantState{}).force_g);
  // std of an increment: q √Δ, to 2 % over 20,000 of them; uncorrelated from one to the next.
  EXPECT_NEAR(std::sqrt(autocovariance(dx, 0)), 0.05 * std::sqrt(0.1), 0.02 * 0.05 * 0.3162);
  EXPECT_NEAR(std::sqrt(autocovariance(dy, 0)), 0.1 * std::sqrt(0.1), 0.02 * 0.1 * 0.3162);
  EXPECT_NEAR(autocovariance(dx, 1) / autocovariance(dx, 0), 0.0, 0.03);
  // Linear between the samples: the midpoint is the mean of its neighbours.
  const Vector3 mid = w.wrench(12.35, PlantState{}).force_g;
  const Vector3 ends =
      0.5 * (w.wrench(12.3, PlantState{}).force_g + w.wrench(12.4, PlantState{}).force_g);
  EXPECT_LT((mid - ends).norm(), 1e-15);
}

TEST(RandomWalk, StartsAtItsStartTimeAndRefusesWhatWouldExhaustMemory) {
  RandomWalkParams p;
  p.start_time = 5.0;
  RandomWalkDisturbance w(p);
  w.reset(1, 40.0);
  EXPECT_EQ(w.wrench(4.99, PlantState{}).force_g, Vector3::Zero());
  EXPECT_NE(w.wrench(10.0, PlantState{}).force_g, Vector3::Zero());
  p.sample_time = 1e-4;
  EXPECT_THROW(RandomWalkDisturbance{p}, std::invalid_argument);
  p.sample_time = 1e-3;
  RandomWalkDisturbance fine(p);
  EXPECT_THROW(fine.reset(1, 1e5), std::invalid_argument);  // 10^8 samples
  YAML::Node bad = YAML::Load("{type: random_walk, sample_time: 0}");
  config::YamlMap m(bad, "test.yaml", "disturbances[0]");
  EXPECT_THROW((void)scenario::build_disturbance_term(m), config::ConfigError);
}

TEST(DisturbanceConfig, BuildsDrydenAndSumOfSinesAndNamesABadKey) {
  YAML::Node ok =
      YAML::Load("{type: dryden, level: moderate, mean_wind: [3, 0, 0], drag: {drag_area: 0.02}}");
  config::YamlMap m(ok, "test.yaml", "disturbances[0]");
  EXPECT_NE(scenario::build_disturbance_term(m), nullptr);
  YAML::Node sines = YAML::Load(
      "{type: sum_of_sines, random_phases: true, force: [{amplitude: 0.1, angular_frequency: 2}]}");
  config::YamlMap s(sines, "test.yaml", "disturbances[0]");
  EXPECT_NE(scenario::build_disturbance_term(s), nullptr);
  YAML::Node bad = YAML::Load("{type: dryden, level: hurricane}");
  config::YamlMap b(bad, "test.yaml", "disturbances[0]");
  try {
    scenario::build_disturbance_term(b);
    FAIL() << "no exception";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("level"), std::string::npos) << e.what();
  }
}

TEST(NoisyDelayedMeasurement, DelaysByWholeSteps) {
  MeasurementParams p;
  p.delay = 0.03;
  NoisyDelayedMeasurement m(p);
  m.reset(1);
  GuidanceInput out;
  for (int k = 0; k < 10; ++k) {
    PlantState s;
    s.r_g.x() = k;
    m.measure(0.01 * k, s, out);
    EXPECT_DOUBLE_EQ(out.r_g.x(), std::max(0, k - 3)) << "step " << k;
  }
}

TEST(NoisyDelayedMeasurement, NoiseHasItsStandardDeviationAndFollowsTheSeed) {
  MeasurementParams p;
  p.position_noise = 0.01;
  NoisyDelayedMeasurement m(p), again(p);
  m.reset(5);
  again.reset(5);
  std::vector<double> x;
  GuidanceInput out, out2;
  for (int k = 0; k < 20000; ++k) {
    m.measure(0.01 * k, PlantState{}, out);
    again.measure(0.01 * k, PlantState{}, out2);
    ASSERT_EQ(out.r_g, out2.r_g);
    x.push_back(out.r_g.x());
  }
  EXPECT_NEAR(std::sqrt(autocovariance(x, 0)), 0.01, 0.0003);
  EXPECT_NEAR(autocovariance(x, 1) / autocovariance(x, 0), 0.0, 0.03);  // white
  EXPECT_DOUBLE_EQ(out.v_g.x(), 0.0);  // no velocity noise asked for
}

// The types as a registry: one registration line each, in the order the unknown-type message
// lists them; a type added to a registry is built like the core's.
TEST(DisturbanceRegistry, ListsEveryTypeAndBuildsAnAddedOne) {
  scenario::DisturbanceRegistry r = scenario::DisturbanceRegistry::with_core_types();
  EXPECT_EQ(r.names(), (std::vector<std::string>{"none", "sinusoid", "constant", "step",
                                                 "sum_of_sines", "random_walk", "dryden"}));
  YAML::Node bad = YAML::Load("{type: gust}");
  config::YamlMap m(bad, "test.yaml", "disturbances[0]");
  try {
    (void)r.build(m);
    FAIL() << "no exception";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(
        std::string(e.what()).find("disturbances[0].type: must be one of none, sinusoid, "
                                   "constant, step, sum_of_sines, random_walk, dryden, got 'gust'"),
        std::string::npos)
        << e.what();
  }
  r.add({"gust", "a test type", [](config::YamlMap& map) {
           return std::make_unique<ConstantDisturbance>(
               Wrench{map.vector("force", Eigen::Vector3d::Zero(), 3), Vector3::Zero()});
         }});
  YAML::Node gust = YAML::Load("{type: gust, force: [1, 2, 3]}");
  config::YamlMap g(gust, "test.yaml", "disturbances[0]");
  std::unique_ptr<Disturbance> d = r.build(g);
  ASSERT_NE(d, nullptr);
}

}  // namespace
}  // namespace wayguide
