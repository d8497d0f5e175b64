#pragma once
// Numbered files named by a printf-style pattern with one integer conversion, such
// as "frames/%06d.png": image sequences, per-frame ground truth. The pattern is user
// input, so it is never handed to printf: only %d, %Nd and %0Nd (N up to 20) are
// understood, and expanded here.
#include <string>

namespace sensable {

// Whether `pattern` holds exactly one such conversion and no other '%'.
bool isIndexPattern(const std::string& pattern);
// The file name for `index`; InputError naming the pattern if it is not an index
// pattern or would not fit a path.
std::string patternFile(const std::string& pattern, int index);

}  // namespace sensable
