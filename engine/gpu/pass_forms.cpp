#include "engine/gpu/pass_forms.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"

namespace sensable::gpu {
namespace {

constexpr const char* kSchema = "sensable-pass-forms/1";

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

FormPolicy effectiveFormPolicy(FormPolicy configured) {
  if (configured != FormPolicy::Cached) return configured;
  const char* env = std::getenv("SENSABLE_PASS_FORMS");
  if (env == nullptr || *env == '\0') return configured;
  const std::string value(env);
  if (value == "cached") return FormPolicy::Cached;
  if (value == "remeasure") return FormPolicy::Remeasure;
  if (value == "first") return FormPolicy::First;
  if (value == "second") return FormPolicy::Second;
  throw InputError("SENSABLE_PASS_FORMS", value, "expected cached, remeasure, first or second");
}

MeasuredForm fastestForm(const std::vector<std::vector<double>>& samples_ms) {
  MeasuredForm best;
  for (std::size_t f = 0; f < samples_ms.size(); ++f) {
    if (samples_ms[f].empty()) throw Error("pass forms: form " + std::to_string(f) + " has no timings");
    best.median_ms.push_back(median(samples_ms[f]));
    if (best.median_ms.back() < best.median_ms[static_cast<std::size_t>(best.form)]) best.form = static_cast<int>(f);
  }
  if (best.median_ms.empty()) throw Error("pass forms: no form to choose from");
  return best;
}

PassFormCache::PassFormCache(std::filesystem::path file, std::string signature)
    : file_(std::move(file)), signature_(std::move(signature)), groups_(readFile()) {}

PassFormCache::Groups PassFormCache::readFile() const {
  Groups groups;
  if (file_.empty()) return groups;
  std::ifstream in(file_, std::ios::binary);
  if (!in) return groups;
  const std::string text{std::istreambuf_iterator<char>(in), {}};
  // A cache is only a saved measurement: anything unexpected means measuring again.
  try {
    const nlohmann::json root = nlohmann::json::parse(text);
    if (root.at("schema") != kSchema || root.at("signature") != signature_) {
      spdlog::debug("pass forms {} were measured on another device, driver or CPU; measuring afresh", file_.string());
      return {};
    }
    for (const auto& [group, passes] : root.at("groups").items())
      for (const auto& [pass, entry] : passes.items()) {
        MeasuredForm m;
        m.form = entry.at("form").get<int>();
        m.median_ms = entry.at("median_ms").get<std::vector<double>>();
        if (m.form < 0 || static_cast<std::size_t>(m.form) >= m.median_ms.size())
          throw Error("form " + std::to_string(m.form) + " was not measured");
        groups[group][pass] = std::move(m);
      }
  } catch (const std::exception& e) {
    spdlog::warn("pass forms {}: {}; measuring afresh", file_.string(), e.what());
    return {};
  }
  return groups;
}

std::map<std::string, MeasuredForm> PassFormCache::lookup(const std::string& group) const {
  const std::lock_guard lock(mutex_);
  const auto it = groups_.find(group);
  return it == groups_.end() ? std::map<std::string, MeasuredForm>{} : it->second;
}

void PassFormCache::store(const std::string& group, const std::map<std::string, MeasuredForm>& choices) {
  const std::lock_guard lock(mutex_);
  // Another process may have measured other groups since this one started.
  for (auto& [name, passes] : readFile()) groups_.try_emplace(name, std::move(passes));
  groups_[group] = choices;
  if (file_.empty()) return;
  nlohmann::json root{{"schema", kSchema}, {"signature", signature_}, {"groups", nlohmann::json::object()}};
  for (const auto& [name, passes] : groups_)
    for (const auto& [pass, m] : passes) root["groups"][name][pass] = {{"form", m.form}, {"median_ms", m.median_ms}};
  if (!writeFileAtomically(file_, root.dump(1)))
    spdlog::warn("could not save pass forms to {}; they will be measured again", file_.string());
}

}  // namespace sensable::gpu
