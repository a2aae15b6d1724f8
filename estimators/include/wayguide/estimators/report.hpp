#pragma once
/// @file
/// What `wayguide identify` writes: DIR/model.yaml (read back by a scenario's
/// `guidance_model: {from_file: ...}`, io/model_file.hpp), DIR/validation.csv and
/// DIR/disturbance.csv (and DIR/other_flight.csv). Everything is rendered in memory first, so
/// that a failed fit writes nothing. The figures are drawn from these files by the command's
/// plotting script (tools/plot_identify.py), not here.

#include <map>
#include <string>

#include "wayguide/estimators/identify.hpp"

namespace wayguide::estimators {

/// Where the identification came from, for the header of model.yaml.
struct ReportContext {
  std::string log;        ///< the log file
  std::string format;     ///< wayguide, csv, acsl, nanobench, ulog
  std::string other_log;  ///< the --validate flight, if any
};

/// model.yaml: `structure`, per channel `stiffness`, `damping` (+ the structure's other
/// parameters), each with `_std`, `nrmse_position`, `nrmse_tracking_error` (and `*_other_flight`),
/// and `rho`, `rho_quantile`, `rho_quantile_level`.
std::string model_yaml(const Identification& fit, const ReportContext& context);

/// File name → contents of every output (model.yaml and the CSVs).
std::map<std::string, std::string> render_outputs(const Identification& fit,
                                                  const ReportContext& context);

/// structures.csv (and its units sidecar) of `--model auto`: one row per structure tried
/// (structure, chosen, fitted, identified_channels, parameters, criterion, the validation
/// tracking-error NRMSE per channel nrmse_tracking_{x,y,z,psi}, and why it gave no model).
std::map<std::string, std::string> selection_outputs(const StructureSelection& selection);

/// Writes the rendered outputs under `dir` (created). Throws std::runtime_error naming the file.
void write_outputs(const std::string& dir, const std::map<std::string, std::string>& outputs);

}  // namespace wayguide::estimators
