// A FlightRecord from a parsed ULog: the topics and fields a PX4 flight logs its position,
// setpoint and heading in, their timestamps checked (docs/identification.md, "Logs").
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "wayguide/estimators/ulog.hpp"

namespace wayguide::estimators {

namespace {

std::string seconds_text(double us) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.6g s", us * 1e-6);
  return buf;
}

/// The samples of `t` (µs) to keep, in order, strictly increasing. A sample stamped more than
/// `max_gap_us` after the sample that follows it, and after the one before it, is a lone jump into
/// the future: it is dropped. A sample not later than the last kept one is dropped. Each kind is
/// a warning naming the first time; when `check_gaps`, a gap longer than `max_gap_us` between
/// kept samples, or more than half the samples dropped, is a LogError naming the times.
std::vector<std::size_t> checked_samples(const std::vector<double>& t, double max_gap_us,
                                         bool check_gaps, const std::string& what,
                                         std::vector<std::string>& warnings) {
  std::vector<std::size_t> keep;
  keep.reserve(t.size());
  std::size_t ahead = 0, back = 0;
  double first_ahead = 0.0, first_back = 0.0, first_back_after = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (keep.empty() || t[i] > t[keep.back()]) {
      keep.push_back(i);
      continue;
    }
    const double last = t[keep.back()];
    const bool last_is_jump =
        last - t[i] > max_gap_us && (keep.size() < 2 || t[i] > t[keep[keep.size() - 2]]);
    if (last_is_jump) {
      if (ahead++ == 0) first_ahead = last;
      keep.back() = i;
    } else {
      if (back++ == 0) {
        first_back = t[i];
        first_back_after = last;
      }
    }
  }
  if (ahead > 0) {
    warnings.push_back(what + ": " + std::to_string(ahead) +
                       " sample(s) stamped far ahead of the samples around them dropped (first: " +
                       seconds_text(first_ahead) + ")");
  }
  if (back > 0) {
    const std::string text = std::to_string(back) + " sample(s) whose timestamp is not after the " +
                             "one before dropped (first: " + seconds_text(first_back) + " after " +
                             seconds_text(first_back_after) + ")";
    if (check_gaps && back > keep.size()) {
      throw LogError(what + ": timestamps go back in time: " + text + ", more than half the log");
    }
    warnings.push_back(what + ": " + text);
  }
  if (check_gaps) {
    for (std::size_t k = 1; k < keep.size(); ++k) {
      const double a = t[keep[k - 1]], b = t[keep[k]];
      if (b - a > max_gap_us) {
        throw LogError(what + ": timestamps jump from " + seconds_text(a) + " to " +
                       seconds_text(b) + ", a gap of more than " + seconds_text(max_gap_us) +
                       " without a sample");
      }
    }
  }
  return keep;
}

}  // namespace

FlightRecord flight_record_from_ulog(const UlogFile& ulog, const std::string& name) {
  const UlogTopic* lp = ulog.topic("vehicle_local_position");
  if (lp == nullptr || lp->empty()) {
    throw LogError(name + ": no samples of 'vehicle_local_position' in the ULog file");
  }
  // The setpoint topic and its field names, in order of preference; the velocity and
  // acceleration of the setpoint where the topic has them (the feed-forward structures use them).
  struct SetpointSource {
    const char* topic;
    const char* x;
    const char* y;
    const char* z;
    const char* yaw;
    const char* velocity[3];
    const char* acceleration[3];
  };
  static const SetpointSource sources[] = {
      {"vehicle_local_position_setpoint",
       "x",
       "y",
       "z",
       "yaw",
       {"vx", "vy", "vz"},
       {"acceleration[0]", "acceleration[1]", "acceleration[2]"}},
      {"trajectory_setpoint",
       "position[0]",
       "position[1]",
       "position[2]",
       "yaw",
       {"velocity[0]", "velocity[1]", "velocity[2]"},
       {"acceleration[0]", "acceleration[1]", "acceleration[2]"}},
      {"trajectory_setpoint",
       "x",
       "y",
       "z",
       "yaw",
       {"vx", "vy", "vz"},
       {"acceleration[0]", "acceleration[1]", "acceleration[2]"}},
      {"position_setpoint_triplet",
       "current.x",
       "current.y",
       "current.z",
       "current.yaw",
       {"current.vx", "current.vy", "current.vz"},
       {"", "", ""}},
  };
  const UlogTopic* sp = nullptr;
  const SetpointSource* src = nullptr;
  for (const auto& s : sources) {
    const UlogTopic* t = ulog.topic(s.topic);
    if (t != nullptr && !t->empty() && t->has_field(s.x)) {
      sp = t;
      src = &s;
      break;
    }
  }
  if (sp == nullptr) {
    throw LogError(name +
                   ": no position setpoint topic (vehicle_local_position_setpoint, "
                   "trajectory_setpoint or position_setpoint_triplet) with samples");
  }
  FlightRecord rec;
  rec.source = name + " (ULog: vehicle_local_position, " + sp->name + ")";
  const auto t_lp = lp->column("timestamp");
  const auto t_sp = sp->column("timestamp");
  const double max_gap_us = ulog_max_gap_s * 1e6;
  const auto keep_lp =
      checked_samples(t_lp, max_gap_us, true, name + ": vehicle_local_position", rec.warnings);
  const auto keep_sp =
      checked_samples(t_sp, max_gap_us, false, name + ": " + sp->name, rec.warnings);
  const std::string yaw_field = lp->has_field("heading") ? "heading" : "yaw";
  std::vector<std::vector<double>> meas = {
      lp->column("x"),  lp->column("y"),  lp->column("z"), lp->column(yaw_field),
      lp->column("vx"), lp->column("vy"), lp->column("vz")};
  std::vector<std::vector<double>> set = {sp->column(src->x), sp->column(src->y),
                                          sp->column(src->z)};
  const bool sp_has_yaw = sp->has_field(src->yaw);
  if (sp_has_yaw) set.push_back(sp->column(src->yaw));
  const auto has_all = [&](const char* const(&fields)[3]) {
    for (const char* f : fields)
      if (*f == '\0' || !sp->has_field(f)) return false;
    return true;
  };
  // The setpoint's velocity and acceleration, held as the position is; PX4 marks an axis it does
  // not feed forward NaN: zero there.
  const bool sp_has_velocity = has_all(src->velocity);
  const bool sp_has_acceleration = has_all(src->acceleration);
  std::vector<std::vector<double>> derivs;
  if (sp_has_velocity)
    for (const char* f : src->velocity) derivs.push_back(sp->column(f));
  if (sp_has_acceleration)
    for (const char* f : src->acceleration) derivs.push_back(sp->column(f));
  std::vector<double> last_deriv(derivs.size(), 0.0);
  std::vector<std::array<double, 6>> deriv_rows;

  std::size_t j = 0;
  std::size_t before_setpoint = 0, non_finite = 0;
  std::vector<double> last(set.size(), std::nan(""));
  std::vector<std::array<double, 12>> rows;
  rows.reserve(keep_lp.size());
  for (const std::size_t i : keep_lp) {
    // Hold the latest setpoint sample at or before this position sample; NaN fields (PX4 marks
    // unused setpoint axes NaN) keep the last finite value.
    while (j < keep_sp.size() && t_sp[keep_sp[j]] <= t_lp[i]) {
      for (std::size_t c = 0; c < set.size(); ++c) {
        const double v = set[c][keep_sp[j]];
        if (std::isfinite(v)) last[c] = v;
      }
      for (std::size_t c = 0; c < derivs.size(); ++c) {
        const double v = derivs[c][keep_sp[j]];
        last_deriv[c] = std::isfinite(v) ? v : 0.0;
      }
      ++j;
    }
    if (j == 0) {
      ++before_setpoint;
      continue;
    }
    std::array<double, 12> row{};
    row[0] = t_lp[i] * 1e-6;
    for (int c = 0; c < 7; ++c) row[1 + c] = meas[static_cast<std::size_t>(c)][i];
    for (std::size_t c = 0; c < set.size(); ++c) row[8 + c] = last[c];
    if (!sp_has_yaw) row[11] = row[4];
    bool finite = true;
    for (double v : row) finite = finite && std::isfinite(v);
    if (!finite) {
      ++non_finite;
      continue;
    }
    rows.push_back(row);
    std::array<double, 6> d{};
    for (std::size_t c = 0; c < derivs.size(); ++c) d[c] = last_deriv[c];
    deriv_rows.push_back(d);
  }
  if (before_setpoint > 0) {
    rec.warnings.push_back(std::to_string(before_setpoint) +
                           " position samples before the first setpoint dropped");
  }
  if (non_finite > 0) {
    rec.warnings.push_back(std::to_string(non_finite) +
                           " samples dropped for a non-finite position, velocity or setpoint");
  }
  if (!sp_has_yaw) rec.warnings.emplace_back("setpoint has no yaw: heading setpoint = heading");
  if (rows.size() < 10) {
    throw LogError(name + ": only " + std::to_string(rows.size()) +
                   " usable samples of vehicle_local_position with a setpoint");
  }
  const auto n = static_cast<Eigen::Index>(rows.size());
  rec.resize(n);
  // NED → z-up: negate z and the heading (clockwise in NED).
  for (Eigen::Index k = 0; k < n; ++k) {
    const auto& r = rows[static_cast<std::size_t>(k)];
    rec.t(k) = r[0];
    rec.position.row(k) << r[1], r[2], -r[3], -r[4];
    rec.velocity.row(k) << r[5], r[6], -r[7], 0.0;
    rec.setpoint.row(k) << r[8], r[9], -r[10], -r[11];
    const auto& d = deriv_rows[static_cast<std::size_t>(k)];
    if (sp_has_velocity) rec.setpoint_velocity.row(k) << d[0], d[1], -d[2], 0.0;
    const std::size_t a = sp_has_velocity ? 3 : 0;
    if (sp_has_acceleration) rec.setpoint_acceleration.row(k) << d[a], d[a + 1], -d[a + 2], 0.0;
  }
  rec.has_setpoint_velocity = sp_has_velocity;
  rec.has_setpoint_acceleration = sp_has_acceleration;
  if (sp_has_velocity || sp_has_acceleration) {
    rec.warnings.push_back(std::string("setpoint ") + (sp_has_velocity ? "velocity" : "") +
                           (sp_has_velocity && sp_has_acceleration ? " and " : "") +
                           (sp_has_acceleration ? "acceleration" : "") + " read from " + sp->name +
                           " (heading: none)");
  }
  unwrap_angle(rec.position.col(3));
  rec.velocity.col(3) = differentiate(rec.t, rec.position.col(3));
  for (Eigen::Index k = 0; k < n; ++k) {
    rec.setpoint(k, 3) =
        rec.position(k, 3) + std::remainder(rec.setpoint(k, 3) - rec.position(k, 3), 2.0 * M_PI);
  }
  rec.warnings.emplace_back("heading rate derived by central differences");
  return rec;
}

}  // namespace wayguide::estimators
