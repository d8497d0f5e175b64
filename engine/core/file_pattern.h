#pragma once
// Numbered files named by a printf pattern with one integer conversion, such as
// "frames/%06d.png": image sequences, per-frame ground truth.
#include <string>

namespace sensable {

// Whether `pattern` holds exactly one conversion (and no literal "%%").
bool isIndexPattern(const std::string& pattern);
// The file name for `index`; InputError naming the pattern if it would not fit a path.
std::string patternFile(const std::string& pattern, int index);

}  // namespace sensable
