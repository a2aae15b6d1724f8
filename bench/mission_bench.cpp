// A kilometre-scale mission flown to its end: 500 waypoints 20 m apart (10 km) at 5 m/s, a
// serpentine at 20 m above home, read from a QGC WPL file with `waypoints.from_mission`.
//
//   bench_mission             fly it without the time series
//   bench_mission --stream D  fly it with the time series streamed to D/timeseries.csv
//
// Prints the steps, the wall time of the flight, the time per step and the peak resident memory
// of the process (getrusage), one `key value` a line. Run each mode in its own process: the peak
// is the process's. docs/missions.md reports the figures.
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>

#include <fmt/format.h>

#include "wayguide/app/results.hpp"
#include "wayguide/app/run.hpp"
#include "wayguide/guidance/agsmc.hpp"
#include "wayguide/scenario/mission_file.hpp"
#include "wayguide/scenario/scenario.hpp"
#include "wayguide/sim/disturbances.hpp"

int main(int argc, char** argv) {
  using namespace wayguide;
  std::optional<std::filesystem::path> stream;
  if (argc == 3 && std::strcmp(argv[1], "--stream") == 0) stream = argv[2];
  else if (argc != 1) {
    std::cerr << "usage: bench_mission [--stream DIR]\n";
    return 2;
  }
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("wayguide-bench-mission-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);

  // 20 rows of 25 waypoints, 20 m apart, rows 20 m apart: 500 waypoints, 499 legs of 20 m.
  const scenario::GeodeticPoint home{47.397742, 8.545594, 488.0};
  std::vector<Waypoint> sequence;
  for (int row = 0; row < 20; ++row)
    for (int col = 0; col < 25; ++col) {
      Waypoint w;
      const int c = row % 2 == 0 ? col : 24 - col;
      w.position_g = Vector3(20.0 * c, 20.0 * row, 20.0);
      sequence.push_back(w);
    }
  std::ofstream(dir / "mission.waypoints") << scenario::write_qgc_wpl(home, sequence);
  std::ofstream(dir / "scenario.yaml")
      << "name: bench_mission\nwaypoints:\n  from_mission: mission.waypoints\n"
      << "reference: {max_speed: 5}\n";
  const scenario::Scenario scenario = scenario::load_scenario((dir / "scenario.yaml").string());

  AgsmcGuidance guidance(AgsmcParams{}, scenario.guidance_model);
  const std::unique_ptr<Disturbance> disturbance = scenario::build_disturbance(scenario);
  std::optional<app::TimeseriesFileWriter> writer;
  if (stream) {
    std::filesystem::create_directories(*stream);
    writer.emplace(*stream / "timeseries.csv", 1);
  }
  const auto start = std::chrono::steady_clock::now();
  const RunResult r = simulate(scenario.sim, guidance, *disturbance, writer ? &*writer : nullptr);
  if (writer) writer->finish();
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  double length = 0.0;
  Vector3 here = scenario.sim.initial_position;
  for (const Waypoint& w : scenario.sim.waypoints) {
    length += (w.position_g - here).norm();
    here = w.position_g;
  }
  std::cout << fmt::format(
      "mode {}\nwaypoints {}\nlength_m {:.0f}\nstatus {}\nwaypoints_reached {}\nflight_time_s "
      "{:.2f}\nsteps {}\nwall_s {:.3f}\nns_per_step {:.0f}\npeak_rss_mb {:.1f}\n",
      stream ? "streamed" : "no_timeseries", scenario.sim.waypoints.size(), length,
      to_string(r.status), r.metrics.waypoints_reached, r.metrics.flight_time_s, r.metrics.steps,
      wall, 1e9 * wall / static_cast<double>(r.metrics.steps),
      static_cast<double>(usage.ru_maxrss) / 1024.0);
  if (stream)
    std::cout << fmt::format(
        "timeseries_mb {:.1f}\n",
        static_cast<double>(std::filesystem::file_size(*stream / "timeseries.csv")) / 1048576.0);
  std::filesystem::remove_all(dir);
  return r.status == MissionStatus::Completed ? 0 : 1;
}
