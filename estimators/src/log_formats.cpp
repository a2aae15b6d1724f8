#include "wayguide/estimators/log_formats.hpp"

#include <algorithm>
#include <stdexcept>

// The list of the estimators' WAYGUIDE_LOG_FORMAT lines (generated; cmake/plugins.cmake).
void wayguide_estimators_log_formats(wayguide::estimators::LogFormatRegistry& registry);

namespace wayguide::estimators {

void LogFormatRegistry::add(LogFormat format) {
  for (LogFormat& f : formats_)
    if (f.name == format.name) {
      f = std::move(format);
      return;
    }
  formats_.push_back(std::move(format));
}

std::vector<std::string> LogFormatRegistry::names() const {
  std::vector<std::string> out;
  for (const LogFormat& f : formats_) out.push_back(f.name);
  return out;
}

std::string LogFormatRegistry::names_text() const {
  std::string out;
  for (const LogFormat& f : formats_) out += (out.empty() ? "" : " | ") + f.name;
  return out;
}

const LogFormat* LogFormatRegistry::find(const std::string& name) const {
  const auto it = std::find_if(formats_.begin(), formats_.end(),
                               [&name](const LogFormat& f) { return f.name == name; });
  return it == formats_.end() ? nullptr : &*it;
}

std::string LogFormatRegistry::guess(const std::string& file, const std::string& fallback) const {
  for (const LogFormat& f : formats_)
    for (const std::string& ext : f.extensions)
      if (file.size() >= ext.size() && file.compare(file.size() - ext.size(), ext.size(), ext) == 0)
        return f.name;
  return fallback;
}

FlightRecord LogFormatRegistry::read(const std::string& file, const std::string& format,
                                     const std::optional<ColumnMapping>& mapping,
                                     std::uintmax_t max_bytes) const {
  const LogFormat* f = find(format);
  if (!f) {
    std::string known;
    for (const LogFormat& g : formats_) known += (known.empty() ? "" : ", ") + g.name;
    throw std::invalid_argument("unknown log format '" + format + "' (known: " + known + ")");
  }
  return f->read(file, mapping, max_bytes);
}

LogFormatRegistry log_formats() {
  LogFormatRegistry r;
  wayguide_estimators_log_formats(r);
  return r;
}

}  // namespace wayguide::estimators
