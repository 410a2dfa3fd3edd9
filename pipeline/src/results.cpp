#include "microcomp/pipeline/results.hpp"

#include <fmt/format.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <fstream>
#include <stdexcept>

namespace microcomp::pipeline {
namespace {

/// Removes ".NAME.partial-PID" / ".NAME.old-PID" folders whose process is gone
/// (a run that was killed); a live run's folder is left alone.
void remove_dead_leftovers(const std::filesystem::path& parent, const std::string& name) {
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(parent, ec)) {
    const std::string f = entry.path().filename().string();
    for (const std::string tag : {".partial-", ".old-"}) {
      const std::string prefix = "." + name + tag;
      if (f.rfind(prefix, 0) != 0) continue;
      const long pid = std::strtol(f.c_str() + prefix.size(), nullptr, 10);
      if (pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH)
        std::filesystem::remove_all(entry.path(), ec);
    }
  }
}

}  // namespace

void ParameterSet::add(const std::string& name, Parameter parameter) {
  if (contains(name)) throw std::logic_error("parameter '" + name + "' added twice");
  if (!std::isfinite(parameter.value) || (parameter.sigma && !std::isfinite(*parameter.sigma)))
    throw std::logic_error("parameter '" + name + "' is not finite");
  entries_.emplace_back(name, std::move(parameter));
}

bool ParameterSet::contains(const std::string& name) const {
  for (const auto& e : entries_)
    if (e.first == name) return true;
  return false;
}

const Parameter& ParameterSet::at(const std::string& name) const {
  for (const auto& e : entries_)
    if (e.first == name) return e.second;
  throw std::out_of_range("no parameter '" + name + "'");
}

nlohmann::ordered_json ParameterSet::to_json(const std::string& device,
                                             const std::string& version) const {
  nlohmann::ordered_json doc;
  doc["device"] = device;
  doc["version"] = version;
  nlohmann::ordered_json params = nlohmann::ordered_json::object();
  for (const auto& [name, p] : entries_) {
    nlohmann::ordered_json j;
    j["value"] = p.value;
    j["unit"] = p.unit;
    j["model"] = p.model;
    j["sigma"] = p.sigma ? nlohmann::ordered_json(*p.sigma) : nlohmann::ordered_json(nullptr);
    j["settings"] = p.settings;
    params[name] = std::move(j);
  }
  doc["parameters"] = std::move(params);
  return doc;
}

void write_csv(const Table& table, const std::filesystem::path& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path.string());
  for (std::size_t c = 0; c < table.columns.size(); ++c) out << (c ? "," : "") << table.columns[c];
  out << '\n';
  for (const auto& row : table.rows) {
    if (row.size() != table.columns.size())
      throw std::logic_error("table " + table.file_name + ": row width differs from header");
    for (std::size_t c = 0; c < row.size(); ++c)
      out << (c ? "," : "") << fmt::format("{:.10g}", row[c]);
    out << '\n';
  }
  if (!out) throw std::runtime_error("error writing " + path.string());
}

ResultsDirectory::ResultsDirectory(std::filesystem::path final_path)
    : final_(std::move(final_path)) {
  if (final_.filename().empty()) final_ = final_.parent_path();
  const auto parent = final_.has_parent_path() ? final_.parent_path() : std::filesystem::path(".");
  std::filesystem::create_directories(parent);
  remove_dead_leftovers(parent, final_.filename().string());
  temporary_ = parent / fmt::format(".{}.partial-{}", final_.filename().string(), ::getpid());
  std::filesystem::remove_all(temporary_);
  std::filesystem::create_directory(temporary_);
}

ResultsDirectory::~ResultsDirectory() {
  if (!committed_) {
    std::error_code ignored;
    std::filesystem::remove_all(temporary_, ignored);
  }
}

std::filesystem::path ResultsDirectory::path(const std::string& file_name) const {
  return temporary_ / file_name;
}

void ResultsDirectory::commit() {
  // Replace an earlier result: move it aside, move the new one in, drop the old.
  const auto parent = temporary_.parent_path();
  const auto old = parent / fmt::format(".{}.old-{}", final_.filename().string(), ::getpid());
  const bool had_previous = std::filesystem::exists(final_);
  if (had_previous) std::filesystem::rename(final_, old);
  std::filesystem::rename(temporary_, final_);
  committed_ = true;
  if (had_previous) std::filesystem::remove_all(old);
}

}  // namespace microcomp::pipeline
