#pragma once
// `sensable calibrate-colours FRAME --size WxH --class NAME=X,Y,W,H ... -o FILE`: the
// overhead camera's marker classes "sampled a priori" (thesis 4.2). Each class takes the
// YUV pixels of a rectangle of a raw UYVY frame in which only that marker shows, and
// becomes their box grown by --margin sigma (perception::sampleColourClass). Writes the
// YAML file perception::loadColourClasses reads.
#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace sensable::tools {

struct CalibrateColoursOptions {
  std::string frame;                 // raw UYVY, width * height * 2 bytes
  std::string size;                  // WIDTHxHEIGHT
  std::vector<std::string> classes;  // NAME=X,Y,W,H
  double margin = 3.0;
  std::string out = "colour_classes.yaml";
};

void addCalibrateColoursOptions(CLI::App& app, CalibrateColoursOptions& options);
int runCalibrateColours(const CalibrateColoursOptions& options);

}  // namespace sensable::tools
