#pragma once
// Which form of a pass runs fastest here, measured once per device, driver and CPU and
// kept in a small JSON file beside the pipeline cache. Passes that can be written more
// than one way (lanes along a row or down a column, for instance) depend on the CPU
// under lavapipe as much as on the device: the same pass ran 1.5-3x slower on an AMD
// EPYC, where gathers are slow. So the choice is made by measuring, never by device
// type. Free of Vulkan headers.
#include <filesystem>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace sensable::gpu {

// How a pass picks its form.
enum class FormPolicy {
  Cached,     // the stored choice; measured once where there is none (the default)
  Remeasure,  // measured again, replacing the stored choice
  First,      // form 0, without measuring
  Second,     // form 1, without measuring
};

// SENSABLE_PASS_FORMS ("cached", "remeasure", "first", "second") where it is set and
// `configured` is Cached; otherwise `configured`. Throws InputError naming the
// variable for any other value.
FormPolicy effectiveFormPolicy(FormPolicy configured);

// One pass's choice, with the median time of each form it was chosen from.
struct MeasuredForm {
  int form = 0;
  std::vector<double> median_ms;  // by form index
};

// The form whose samples have the lowest median (ties go to the lower index).
// `samples_ms[f]` holds form f's timings; throws Error when a form has none.
MeasuredForm fastestForm(const std::vector<std::vector<double>>& samples_ms);

class PassFormCache {
 public:
  // `file` empty: kept in memory only. `signature` names the device, driver build and
  // CPU; a file written under another signature is ignored and later replaced.
  PassFormCache(std::filesystem::path file, std::string signature);

  // The choices stored for `group` (one configuration of one module, for example
  // "frontend gray8 1024x768"), by pass name; empty when none is stored.
  std::map<std::string, MeasuredForm> lookup(const std::string& group) const;
  // Stores `choices` for `group` and rewrites the file at once, atomically, merged
  // with whatever another process stored meanwhile. A file that cannot be written
  // only costs a measurement next time (logged).
  void store(const std::string& group, const std::map<std::string, MeasuredForm>& choices);

  const std::filesystem::path& file() const { return file_; }
  const std::string& signature() const { return signature_; }

 private:
  using Groups = std::map<std::string, std::map<std::string, MeasuredForm>>;
  Groups readFile() const;  // this signature's groups; empty when absent or unreadable

  std::filesystem::path file_;
  std::string signature_;
  mutable std::mutex mutex_;
  Groups groups_;
};

}  // namespace sensable::gpu
