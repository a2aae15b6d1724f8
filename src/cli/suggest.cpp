// "Did you mean": a command line's unknown command or long option named with the closest known
// one, before CLI11 reads the rest of it (where a misspelt option's value would be taken for a
// positional argument: `run --guidence agsmc` would look for a scenario file called agsmc).
#include <algorithm>
#include <string>
#include <vector>

#include "commands.hpp"

namespace wayguide::cli {
namespace {

// The closest of `known` to `name` within a distance that a typo makes (a third of the name,
// at least 1, at most 3); empty when none is that close.
std::string closest(const std::string& name, const std::vector<std::string>& known) {
  const std::size_t allowed = std::clamp<std::size_t>(name.size() / 3, 1, 3);
  std::string best;
  std::size_t best_distance = allowed + 1;
  for (const std::string& k : known) {
    const std::size_t d = edit_distance(name, k);
    if (d < best_distance) {
      best = k;
      best_distance = d;
    }
  }
  return best;
}

std::vector<std::string> long_names(const CLI::App& app) {
  std::vector<std::string> out;
  for (const CLI::Option* o : app.get_options())
    for (const std::string& n : o->get_lnames()) out.push_back(n);
  return out;
}

const CLI::App* subcommand_named(const CLI::App& app, const std::string& name) {
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    if (sub->get_name() == name) return sub;
  return nullptr;
}

std::vector<std::string> subcommand_names(const CLI::App& app) {
  std::vector<std::string> out;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    out.push_back(sub->get_name());
  return out;
}

}  // namespace

std::size_t edit_distance(const std::string& a, const std::string& b) {
  // Optimal string alignment: a swap of two neighbours ("rnu" for "run") counts as one edit.
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i)
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[n][m];
}

std::string unknown_name_error(const CLI::App& app, const std::vector<std::string>& args) {
  const CLI::App* command = &app;
  std::string path = app.get_name();
  bool chose = false;
  for (const std::string& arg : args) {
    if (arg == "--") break;  // what follows is positional
    if (arg.rfind("--", 0) == 0) {
      const std::size_t eq = arg.find('=');  // std::string::npos - 2 still reads to the end
      const std::string name = arg.substr(2, eq == std::string::npos ? eq : eq - 2);
      std::vector<std::string> known = long_names(*command);
      if (command != &app)
        for (const std::string& n : long_names(app)) known.push_back(n);
      if (name.empty() || std::find(known.begin(), known.end(), name) != known.end()) continue;
      const std::string near = closest(name, known);
      if (!near.empty())
        return "unknown option '--" + name + "' for '" + path + "'; did you mean '--" + near + "'?";
      continue;  // CLI11 says what it makes of it
    }
    if (arg.rfind('-', 0) == 0) continue;  // a short option, or a negative number
    if (const CLI::App* sub = subcommand_named(*command, arg)) {
      command = sub;
      path += " " + arg;
      chose = true;
      continue;
    }
    if (!chose && command == &app) {
      const std::vector<std::string> names = subcommand_names(app);
      const std::string near = closest(arg, names);
      std::string list;
      for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
      return "unknown command '" + arg + "'" +
             (near.empty() ? "" : "; did you mean '" + near + "'?") + " (commands: " + list + ")";
    }
  }
  return {};
}

}  // namespace wayguide::cli
