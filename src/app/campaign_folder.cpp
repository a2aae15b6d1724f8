// A campaign's folder: what it may hold before a campaign writes there, the campaign file as
// flown (its scenario paths relative to the folder) and its manifest.
#include "wayguide/app/campaign.hpp"

#include <algorithm>
#include <set>
#include <system_error>

#include "wayguide/app/manifest.hpp"
#include "wayguide/app/result_folder.hpp"
#include "wayguide/config/messages.hpp"

namespace wayguide::app {

using config::ConfigError;
using config::parse_yaml_text;

namespace {

// What a campaign folder may hold: its own files, and the folders of its report and workers.
bool is_campaign_file(const std::string& name) {
  for (const char* own :
       {"runs.csv", "runs.units.json", "timing.csv", "timing.units.json", "campaign.yaml",
        "manifest.json", "journal.csv", "shard.json", "report.html", "log.txt", "stdout.txt"})
    if (name == own) return true;
  return false;
}

bool is_trajectory_file(const std::string& name) {
  const auto ends = [&name](const std::string& tail) {
    return name.size() > tail.size() &&
           name.compare(name.size() - tail.size(), tail.size(), tail) == 0;
  };
  return ends(".csv") || ends(".units.json");
}

}  // namespace

void prepare_campaign_folder(const std::filesystem::path& dir, bool resume,
                             const std::vector<std::filesystem::path>& keep) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return;
  std::vector<fs::path> owned;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
    const fs::path name = entry.path().filename();
    if (is_leftover_of_a_writer(name)) continue;
    const std::string s = name.string();
    // A folder that holds what is kept (the shards a merge reads, as the SLURM and GNU parallel
    // recipes keep them in DIR/shards) is the user's, neither foreign nor cleared.
    if (entry.is_directory()) {
      const fs::path inside = fs::weakly_canonical(entry.path(), ec);
      const bool holds_kept = std::any_of(keep.begin(), keep.end(), [&](const fs::path& k) {
        const fs::path whole = fs::weakly_canonical(k, ec);
        const auto mismatch =
            std::mismatch(inside.begin(), inside.end(), whole.begin(), whole.end());
        return mismatch.first == inside.end();
      });
      if (holds_kept) continue;
    }
    if (entry.is_directory() && (s == "report" || s == ".workers")) {
      owned.push_back(entry.path());
      continue;
    }
    if (entry.is_directory() && s == "trajectories") {
      for (const fs::directory_entry& inner : fs::directory_iterator(entry.path())) {
        const std::string f = inner.path().filename().string();
        if (!(inner.is_regular_file() && is_trajectory_file(f)) &&
            !is_leftover_of_a_writer(inner.path().filename()))
          throw ConfigError("campaign: the output folder '" + dir.string() + "' holds '" +
                            (name / f).string() +
                            "', which a campaign does not write: choose another folder (-o)");
      }
      owned.push_back(entry.path());
      continue;
    }
    if (entry.is_regular_file() && is_campaign_file(s)) {
      owned.push_back(entry.path());
      continue;
    }
    throw ConfigError("campaign: the output folder '" + dir.string() + "' holds '" + s +
                      "', which is not a campaign's result: choose another folder (-o)");
  }
  if (resume) return;
  // An earlier campaign's results go before any of this one's are written.
  std::size_t removed = 0;
  for (const fs::path& p : owned) {
    const fs::path whole = fs::weakly_canonical(p, ec);
    const bool holds_kept = std::any_of(keep.begin(), keep.end(), [&](const fs::path& k) {
      const fs::path rel = fs::weakly_canonical(k, ec).lexically_relative(whole);
      return !rel.empty() && *rel.begin() != "..";
    });
    if (holds_kept) continue;
    removed += fs::remove_all(p, ec) > 0 ? 1 : 0;
    if (ec)
      throw std::runtime_error("campaign: cannot remove '" + p.string() +
                               "' of an earlier campaign: " + ec.message());
  }
  if (removed > 0)
    config::note("campaign: removed an earlier campaign's results from " + dir.string());
}

std::string relocated_campaign_yaml(const std::string& text, const std::string& file,
                                    const std::filesystem::path& from_dir,
                                    const std::filesystem::path& to_dir) {
  namespace fs = std::filesystem;
  if (text.empty()) return text;  // a campaign given as a tree (Python), not read from a file
  YAML::Node root = parse_yaml_text(text, file);
  if (!root.IsMap() || !root["scenarios"] || !root["scenarios"].IsSequence()) return text;
  std::error_code ec;
  const fs::path to = fs::weakly_canonical(fs::absolute(to_dir), ec);
  for (std::size_t i = 0; i < root["scenarios"].size(); ++i) {
    YAML::Node entry = root["scenarios"][i];
    if (!entry.IsScalar()) continue;
    const fs::path p = entry.Scalar();
    if (p.is_absolute()) continue;
    const fs::path target = fs::weakly_canonical(fs::absolute(from_dir / p), ec);
    const fs::path rel = target.lexically_relative(to);
    entry = (rel.empty() ? target : rel).generic_string();
  }
  return "# The campaign as flown; its scenario paths are relative to this folder.\n" +
         YAML::Dump(root) + "\n";
}

std::string campaign_manifest_json(const Campaign& campaign) {
  Manifest m;
  m.command = "campaign";
  for (const CampaignCombination& c : campaign.combinations)
    m.scenarios.push_back({c.scenario, c.scenario_file, c.setting, c.yaml});
  std::set<std::uint64_t> seeds;
  std::vector<std::string> laws;
  for (const CampaignRun& r : campaign.runs) {
    seeds.insert(r.seed);
    if (std::find(laws.begin(), laws.end(), r.method) == laws.end()) laws.push_back(r.method);
  }
  m.seeds.assign(seeds.begin(), seeds.end());
  m.guidance = laws;
  m.extra["campaign"] = campaign.name;
  m.extra["campaign_file"] = campaign.file;
  m.extra["quick"] = campaign.quick;
  m.extra["runs"] = campaign.runs.size();
  return manifest_json(m);
}

}  // namespace wayguide::app
