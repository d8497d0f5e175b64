#include "bench/suite.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <set>

#include "engine/core/file_exists.h"
#include "engine/core/error.h"
#include "engine/core/file_pattern.h"
#include "engine/track/tracker_config.h"

namespace sensable::bench {
namespace fs = std::filesystem;
namespace {

// Reads one mapping of the suite with strict keys; `where` is its place, such as
// "suite.yaml: sequences[2]".
class Fields {
 public:
  Fields(const YAML::Node& node, std::string where, std::set<std::string> known) : node_(node), where_(std::move(where)) {
    if (!node.IsMap()) throw InputError(where_, "value", "must be a mapping of keys");
    for (const auto& item : node) {
      if (!item.first.IsScalar())
        throw InputError(where_, "key", "a list or a mapping stands where a key's name belongs, at line " + std::to_string(item.first.Mark().line + 1));
      const std::string key = item.first.Scalar();
      if (!known.count(key)) throw InputError(where_, key, "is not a suite key");
    }
  }
  bool has(const std::string& key) const { return bool(node_[key]); }
  template <class T>
  T get(const std::string& key) const {
    if (!has(key)) throw InputError(where_, key, "is missing");
    try {
      return node_[key].as<T>();
    } catch (const YAML::Exception&) {
      throw InputError(where_, key, "has the wrong type");
    }
  }
  template <class T>
  T get(const std::string& key, T fallback) const {
    return has(key) ? get<T>(key) : fallback;
  }
  // A string, or a list of them.
  std::vector<std::string> strings(const std::string& key) const {
    if (!has(key)) throw InputError(where_, key, "is missing");
    if (node_[key].IsSequence()) return get<std::vector<std::string>>(key);
    return {get<std::string>(key)};
  }
  const YAML::Node& node() const { return node_; }
  const std::string& where() const { return where_; }

 private:
  YAML::Node node_;
  std::string where_;
};

// `path` relative to the suite's directory, which must exist.
std::string existing(const fs::path& base, const std::string& path, const std::string& where, const std::string& key) {
  const fs::path full = fs::path(path).is_absolute() ? fs::path(path) : base / path;
  if (!fileExists(full)) throw InputError(where, key, path + " does not exist");
  return full.lexically_normal().string();
}

SuiteFrames framesOf(const Fields& f, const fs::path& base) {
  const int kinds = int(f.has("images")) + int(f.has("video")) + int(f.has("raw"));
  if (kinds != 1) throw InputError(f.where(), "frames", "give exactly one of images, video or raw");
  SuiteFrames frames;
  if (f.has("images")) {
    const std::string pattern = f.get<std::string>("images");
    frames.first = f.get<int>("first", 0);
    const fs::path full = fs::path(pattern).is_absolute() ? fs::path(pattern) : base / pattern;
    frames.path = full.lexically_normal().string();
    if (!isIndexPattern(pattern)) throw InputError(f.where(), "images", "needs one integer conversion such as %04d");
    if (!fileExists(patternFile(frames.path, frames.first)))
      throw InputError(f.where(), "images", "no frame " + std::to_string(frames.first) + " at " + pattern);
  } else if (f.has("video")) {
    frames.kind = SuiteFrames::Kind::Video;
    frames.path = existing(base, f.get<std::string>("video"), f.where(), "video");
  } else {
    frames.kind = SuiteFrames::Kind::Raw;
    const Fields raw(f.node()["raw"], f.where() + ".raw", {"path", "format"});
    frames.path = existing(base, raw.get<std::string>("path"), raw.where(), "path");
    frames.format = image::parsePixelFormat(raw.get<std::string>("format"), raw.where() + ": format");
  }
  if (f.has("first") && frames.kind != SuiteFrames::Kind::Images) throw InputError(f.where(), "first", "applies to images only");
  return frames;
}

eval::ReferenceSpec referenceOf(const YAML::Node& node, const std::string& where, const fs::path& base) {
  const Fields g(node, where, {"format", "path", "first", "object", "time_tolerance"});
  eval::ReferenceSpec spec;
  spec.format = eval::poseFormatNamed(g.get<std::string>("format"), where);
  const std::string path = g.get<std::string>("path");
  // A matrices pattern names files that need not all exist; the others must.
  spec.path = spec.format == eval::PoseFormat::Matrices ? (base / path).lexically_normal().string() : existing(base, path, where, "path");
  spec.first_index = g.get<int>("first", 0);
  spec.object = g.get<int>("object", 0);
  spec.time_tolerance = g.get<double>("time_tolerance", spec.time_tolerance);
  if (!(spec.time_tolerance > 0)) throw InputError(where, "time_tolerance", "must be positive");
  return spec;
}

SuiteSynthetic syntheticOf(const YAML::Node& node, const std::string& where, const fs::path& base) {
  const Fields g(node, where, {"scene", "trajectory", "width", "height", "fps", "duration", "noise", "motion_blur", "exposure",
                               "occluder", "seed"});
  SuiteSynthetic s;
  s.scene = existing(base, g.get<std::string>("scene"), where, "scene");
  s.trajectory = g.get<std::string>("trajectory");
  s.width = g.get<int>("width", s.width), s.height = g.get<int>("height", s.height);
  s.fps = g.get<double>("fps", s.fps), s.duration = g.get<double>("duration", s.duration);
  s.noise = g.get<double>("noise", 0), s.motion_blur = g.get<double>("motion_blur", 0), s.exposure = g.get<double>("exposure", 0);
  s.occluder = g.get<bool>("occluder", false);
  s.seed = g.get<unsigned>("seed", 1);
  if (s.width < 16 || s.height < 16) throw InputError(where, "width, height", "must be at least 16 pixels");
  if (!(s.fps > 0) || !(s.duration >= 0)) throw InputError(where, "fps, duration", "need fps > 0 and duration >= 0");
  return s;
}

SuiteAutoInit autoInitOf(const YAML::Node& node, const std::string& where, const fs::path& base) {
  const Fields g(node, where, {"models", "views", "min_elevation", "max_elevation", "min_azimuth", "max_azimuth", "fill", "ratio",
                               "reacquire", "lost_frames"});
  SuiteAutoInit a;
  if (g.has("models"))
    for (const std::string& m : g.strings("models")) a.models.push_back(m == "-" ? m : existing(base, m, where, "models"));
  init::ViewSphere& v = a.views;
  v.views = g.get<int>("views", v.views);
  v.min_elevation_deg = g.get<double>("min_elevation", v.min_elevation_deg), v.max_elevation_deg = g.get<double>("max_elevation", v.max_elevation_deg);
  v.min_azimuth_deg = g.get<double>("min_azimuth", v.min_azimuth_deg), v.max_azimuth_deg = g.get<double>("max_azimuth", v.max_azimuth_deg);
  v.fill = g.get<double>("fill", v.fill);
  a.ratio = g.get<double>("ratio", a.ratio);
  a.reacquire = g.get<bool>("reacquire", false);
  a.lost_frames = g.get<int>("lost_frames", a.lost_frames);
  // The rest (an empty band, a fill outside (0, 1]) is checked where the views are made.
  if (v.views < 1) throw InputError(where, "views", "must be at least 1");
  if (!(a.ratio > 0 && a.ratio < 1)) throw InputError(where, "ratio", "must be in (0, 1)");
  if (a.lost_frames < 1) throw InputError(where, "lost_frames", "must be at least 1");
  return a;
}

// `init`: a pose file per model, "auto" for all of them, or a list mixing the two.
std::vector<std::string> initialPosesOf(const Fields& f, const fs::path& base, std::size_t models) {
  std::vector<std::string> init = f.strings("init");
  if (init.size() == 1 && init[0] == "auto") init.assign(models, "auto");
  if (init.size() != models)
    throw InputError(f.where(), "init", std::to_string(init.size()) + " poses for " + std::to_string(models) + " models");
  for (std::string& p : init)
    if (p != "auto") p = existing(base, p, f.where(), "init");
  return init;
}

void checkAutoInitUsed(const Fields& f, const SuiteSequence& s) {
  if (f.has("auto_init") && !s.auto_init.reacquire && std::find(s.init.begin(), s.init.end(), "auto") == s.init.end())
    throw InputError(f.where(), "auto_init", "is used only with init: auto or reacquire: true");
}

SuiteSequence sequenceOf(const YAML::Node& node, const std::string& where, const fs::path& base) {
  const Fields f(node, where, {"name", "images", "first", "video", "raw", "camera", "models", "init", "fps", "timestamps",
                               "ground_truth", "config", "synthetic", "auto_init"});
  SuiteSequence s;
  s.where = where;
  s.name = f.get<std::string>("name");
  if (s.name.empty() || s.name.find_first_of("/\\ ") != std::string::npos)
    throw InputError(where, "name", "must be a non-empty file name without spaces or slashes");
  if (f.has("config")) {
    s.config = YAML::Dump(node["config"]);
    track::parseTrackerConfig(s.config, where + ".config");  // refuse bad keys now, not after an hour of running
  }
  if (f.has("synthetic")) {
    for (const char* key : {"images", "video", "raw", "camera", "models", "fps", "timestamps", "ground_truth"})
      if (f.has(key)) throw InputError(where, key, "does not go with synthetic, which makes its own");
    s.synthetic = syntheticOf(node["synthetic"], where + ".synthetic", base);
    if (f.has("init") && f.strings("init") != std::vector<std::string>{"auto"})
      throw InputError(where, "init", "a synthetic sequence starts at its true poses, or says auto");
    if (f.has("init")) s.init = {"auto"};  // for each of the scene's tracked objects, once they are known
  }
  if (f.has("auto_init")) {
    s.auto_init = autoInitOf(node["auto_init"], where + ".auto_init", base);
    if (s.synthetic && !s.auto_init.models.empty())
      throw InputError(where + ".auto_init", "models", "a synthetic sequence's scene has textured models already");
  }
  if (s.synthetic) {
    checkAutoInitUsed(f, s);
    return s;
  }
  s.frames = framesOf(f, base);
  s.camera = existing(base, f.get<std::string>("camera"), where, "camera");
  for (const std::string& m : f.strings("models")) s.models.push_back(existing(base, m, where, "models"));
  s.init = initialPosesOf(f, base, s.models.size());
  checkAutoInitUsed(f, s);
  if (!s.auto_init.models.empty() && s.auto_init.models.size() != s.models.size())
    throw InputError(where + ".auto_init", "models", std::to_string(s.auto_init.models.size()) + " for " +
                                                         std::to_string(s.models.size()) + " models");
  s.fps = f.get<double>("fps", 30);
  if (!(s.fps > 0)) throw InputError(where, "fps", "must be positive");
  if (f.has("timestamps")) s.timestamps = existing(base, f.get<std::string>("timestamps"), where, "timestamps");
  if (f.has("ground_truth")) {
    const YAML::Node gt = node["ground_truth"];
    if (gt.IsSequence()) {
      for (std::size_t i = 0; i < gt.size(); ++i)
        s.ground_truth.push_back(referenceOf(gt[i], where + ".ground_truth[" + std::to_string(i) + "]", base));
    } else {
      s.ground_truth.push_back(referenceOf(gt, where + ".ground_truth", base));
    }
    if (s.ground_truth.size() != s.models.size())
      throw InputError(where, "ground_truth", std::to_string(s.ground_truth.size()) + " references for " +
                                                  std::to_string(s.models.size()) + " models");
  }
  return s;
}

}  // namespace

Suite loadSuite(const std::string& path) {
  if (const char* problem = unreadableFileProblem(path)) throw InputError(path, "suite", problem);
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw ParseError(path, e.mark.line + 1, e.msg);
  }
  const Fields top(root, path, {"suite", "sequences"});
  Suite suite;
  suite.path = path;
  suite.name = top.get<std::string>("suite", fs::path(path).stem().string());
  const YAML::Node list = root["sequences"];
  if (!list || !list.IsSequence() || list.size() == 0) throw InputError(path, "sequences", "must be a non-empty list");
  const fs::path base = fs::absolute(path).parent_path();
  std::set<std::string> names;
  for (std::size_t i = 0; i < list.size(); ++i) {
    SuiteSequence s = sequenceOf(list[i], path + ": sequences[" + std::to_string(i) + "]", base);
    if (!names.insert(s.name).second) throw InputError(s.where, "name", "'" + s.name + "' is used twice");
    suite.sequences.push_back(std::move(s));
  }
  return suite;
}

}  // namespace sensable::bench
