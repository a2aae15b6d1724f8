#pragma once
/// @file
/// Wind: a mean plus Dryden turbulence (MIL-F-8785C, low altitude), acting on the vehicle through
/// a drag model; and sums of sines. Forces in ground coordinates (N). docs/campaigns.md gives
/// the spectra and the drag coefficient's origin.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "wayguide/fields.hpp"
#include "wayguide/vehicle/disturbance.hpp"

namespace wayguide {

/// MIL-F-8785C turbulence severity, by the wind speed at 20 ft (W20): light 15 kt, moderate
/// 30 kt, severe 45 kt.
enum class TurbulenceLevel { Light, Moderate, Severe };
double wind_speed_at_20ft(TurbulenceLevel level);                 ///< m/s
TurbulenceLevel parse_turbulence_level(const std::string& text);  ///< throws invalid_argument

/// Low-altitude Dryden parameters (MIL-F-8785C §3.7.2.3), in SI.
struct DrydenParams {
  double w20 = 7.716;       ///< wind speed at 6.1 m (20 ft), m/s; sets σ_w = 0.1 W20
  double altitude = 3.048;  ///< h, m; clamped to [3.048, 304.8] (10–1000 ft, the model's range)
  Vector3 mean_wind_g = Vector3::Zero();  ///< mean wind, ground, m/s (sets the u axis)
  /// Speed at which the frozen turbulence is carried past the vehicle (Taylor's hypothesis), m/s.
  /// ≤ 0: ‖mean_wind‖, floored at `min_airspeed`.
  double airspeed = -1.0;
  double min_airspeed = 1.0;  ///< m/s
  double sample_time = 0.01;  ///< step of the generated gust series, s (linear in between)

  /// The fields, once (wayguide/fields.hpp), from which validate(), the reader of a
  /// `type: dryden` disturbance and its table in docs/scenarios.md follow, in the order the
  /// reader reads them. The reader's `level`, which sets w20 from a turbulence level, is not a
  /// field: it stays hand-written, before w20.
  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    v.field({"w20", "m/s", "W20, the wind speed at 6.1 m (20 ft); sets σ_w = 0.1 W20",
             FieldRule::NonNegative},
            self.w20);
    v.field({"altitude", "m", "h; clamped to [3.048, 304.8] (10–1000 ft, the model's range)",
             FieldRule::Positive},
            self.altitude);
    v.field({"mean_wind", "m/s", "mean wind, ground frame (sets the gusts' u axis)"},
            self.mean_wind_g);
    v.field({"airspeed", "m/s",
             "V, the speed the frozen turbulence passes at; <= 0: ‖mean_wind‖, at least "
             "min_airspeed"},
            self.airspeed);
    v.field({"min_airspeed", "m/s", "floor of V", FieldRule::Positive}, self.min_airspeed);
    v.field({"sample_time", "s", "step of the generated gust series (linear in between)",
             FieldRule::Positive},
            self.sample_time);
  }

  /// Throws std::invalid_argument naming the field and the bad value
  /// ("dryden.altitude must be > 0, got 0").
  void validate() const;

  /// Turbulence scales and intensities: (L_u, L_v, L_w) in m, (σ_u, σ_v, σ_w) in m/s.
  Vector3 length_scales() const;
  Vector3 intensities() const;
  double effective_airspeed() const;  ///< V, m/s
};

/// Drag on the vehicle from its velocity relative to the air:
/// f = ½ ρ C_D A ‖v_rel‖ v_rel + c_lin v_rel, v_rel = v_wind − v_vehicle.
struct DragParams {
  double air_density = 1.225;  ///< ρ, kg/m³ (ISA sea level)
  double drag_area =
      0.01;  ///< C_D A, m²: about 0.01 m² of a 1 kg quadrotor's body seen side-on, C_D ≈ 1
  double linear_coefficient = 0.0;  ///< c_lin, N s/m (rotor-induced drag; 0 by default)

  /// The fields, once (wayguide/fields.hpp), for validate(), the reader of a `type: dryden`
  /// disturbance's `drag` and its table in docs/scenarios.md.
  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    v.field({"air_density", "kg/m³", "ρ (ISA sea level)", FieldRule::Positive}, self.air_density);
    v.field({"drag_area", "m²", "C_D A: about a 1 kg quadrotor's body seen side-on, C_D ≈ 1",
             FieldRule::NonNegative},
            self.drag_area);
    v.field({"linear_coefficient", "N s/m", "c_lin (rotor-induced drag)", FieldRule::NonNegative},
            self.linear_coefficient);
  }

  /// Throws std::invalid_argument naming the field and the bad value
  /// ("drag.drag_area must be >= 0, got -1").
  void validate() const;
  Vector3 force(const Vector3& relative_air_velocity_g) const;  ///< N
};

/// One-sided spectra of the Dryden model in temporal frequency ω (rad/s), with ∫₀^∞ Φ dω = σ²:
/// Φ_u = σ_u² (2 L_u / πV) / (1 + (L_u ω/V)²),
/// Φ_{v,w} = σ² (L / πV) (1 + 3 (L ω/V)²) / (1 + (L ω/V)²)².
double dryden_longitudinal_psd(double omega, double sigma, double length, double airspeed);
double dryden_transverse_psd(double omega, double sigma, double length, double airspeed);
/// The matching autocorrelations, R(τ) = σ² e^{−Vτ/L} and σ² (1 − Vτ/2L) e^{−Vτ/L}.
double dryden_longitudinal_autocorrelation(double tau, double sigma, double length,
                                           double airspeed);
double dryden_transverse_autocorrelation(double tau, double sigma, double length, double airspeed);

/// Mean wind plus Dryden gusts, through DragParams. The gust series (u along the mean wind, v
/// horizontal and normal to it, w up) is drawn in reset(seed, duration) by exact discretisation
/// of the shaping filters, started in their stationary distribution; wrench() interpolates it.
class DrydenWind final : public Disturbance {
 public:
  static constexpr const char* kName = "dryden";  ///< its name in scenario files
  DrydenWind(const DrydenParams& dryden, const DragParams& drag);
  Wrench wrench(double t, const PlantState& state) const override;
  void reset(std::uint64_t seed, double duration) override;
  /// Refuses a flight that needs more than 10^7 gust samples (duration / sample_time).
  void check_horizon(double duration) const override;

  /// Wind velocity (ground, m/s) at t: the mean plus the gusts.
  Vector3 wind_g(double t) const;
  /// The gust components (u, v, w) at the samples, m/s.
  const std::vector<Vector3>& gust_samples() const { return gusts_; }
  const DrydenParams& params() const { return dryden_; }

 private:
  DrydenParams dryden_;
  DragParams drag_;
  Matrix3 axes_ = Matrix3::Identity();  ///< columns: u, v, w directions in ground
  std::vector<Vector3> gusts_;

  /// The samples a flight of `duration` s needs (one past the end); throws past 10^7.
  std::size_t sample_count(double duration) const;
};

/// Σ_k a_k sin(ω_k t + φ_k) on each force axis (ground, N) and torque axis (body, N m). With
/// `random_phases`, every φ is drawn uniformly on [0, 2π) from the run's seed in reset().
struct SineComponent {
  Vector3 amplitude = Vector3::Zero();  ///< N (force) or N m (torque), per axis
  double angular_frequency = 1.0;       ///< ω, rad/s
  Vector3 phase = Vector3::Zero();      ///< φ per axis, rad

  /// The fields, once (wayguide/fields.hpp), for the reader of a `type: sum_of_sines`
  /// disturbance's `force` and `torque` items and their table in docs/scenarios.md.
  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    v.field({"amplitude", "N (torque: N m)", "a_k per axis; one number: the same on every axis"},
            self.amplitude);
    v.field({"angular_frequency", "rad/s", "ω_k, one for the three axes"}, self.angular_frequency);
    v.field({"phase", "rad", "φ_k per axis (drawn instead with random_phases: true)"}, self.phase);
  }
};

class SumOfSines final : public Disturbance {
 public:
  static constexpr const char* kName = "sum_of_sines";  ///< its name in scenario files
  SumOfSines(std::vector<SineComponent> force_g, std::vector<SineComponent> torque_b,
             bool random_phases);
  Wrench wrench(double t, const PlantState& state) const override;
  void reset(std::uint64_t seed, double duration) override;
  const std::vector<SineComponent>& force() const { return force_; }
  const std::vector<SineComponent>& torque() const { return torque_; }

 private:
  std::vector<SineComponent> force_;
  std::vector<SineComponent> torque_;
  bool random_phases_;
};

}  // namespace wayguide
