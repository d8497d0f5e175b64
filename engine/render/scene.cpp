#include "engine/render/scene.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/core/error.h"
#include "engine/render/model_loaders.h"
#include "engine/render/procedural.h"
#include "engine/render/shapes.h"

namespace sensable::render {
namespace {

using nlohmann::json;

class Fields {
 public:
  Fields(std::string source) : source_(std::move(source)) {}
  [[noreturn]] void fail(const std::string& field, const std::string& problem) const { throw InputError(source_, field, problem); }

  double number(const json& j, const std::string& field, const char* key, double fallback, bool required = false) const {
    if (!j.contains(key)) {
      if (required) fail(field + "." + key, "is missing");
      return fallback;
    }
    const json& v = j.at(key);
    if (!v.is_number() || !std::isfinite(v.get<double>())) fail(field + "." + key, "must be a finite number");
    return v.get<double>();
  }
  double positive(const json& j, const std::string& field, const char* key, double fallback, bool required = false) const {
    const double v = number(j, field, key, fallback, required);
    if (!(v > 0)) fail(field + "." + key, "must be positive");
    return v;
  }
  Eigen::VectorXd vector(const json& j, const std::string& field, const char* key, int n, Eigen::VectorXd fallback,
                         bool required = false) const {
    if (!j.contains(key)) {
      if (required) fail(field + "." + key, "is missing");
      return fallback;
    }
    const json& v = j.at(key);
    if (!v.is_array() || int(v.size()) != n) fail(field + "." + key, "must be an array of " + std::to_string(n) + " numbers");
    Eigen::VectorXd out(n);
    for (int i = 0; i < n; ++i) {
      if (!v[std::size_t(i)].is_number() || !std::isfinite(v[std::size_t(i)].get<double>()))
        fail(field + "." + key, "must hold finite numbers");
      out[i] = v[std::size_t(i)].get<double>();
    }
    return out;
  }
  bool flag(const json& j, const std::string& field, const char* key, bool fallback) const {
    if (!j.contains(key)) return fallback;
    if (!j.at(key).is_boolean()) fail(field + "." + key, "must be true or false");
    return j.at(key).get<bool>();
  }
  std::string text(const json& j, const std::string& field, const char* key, const std::string& fallback) const {
    if (!j.contains(key)) return fallback;
    if (!j.at(key).is_string()) fail(field + "." + key, "must be a string");
    return j.at(key).get<std::string>();
  }

 private:
  std::string source_;
};

Eigen::Isometry3d poseOf(const Fields& f, const json& obj, const std::string& field) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  if (!obj.contains("pose")) return pose;
  const json& p = obj.at("pose");
  if (!p.is_object()) f.fail(field + ".pose", "must be an object");
  pose.translation() = f.vector(p, field + ".pose", "translation", 3, Eigen::Vector3d::Zero());
  const Eigen::Vector3d rpy = f.vector(p, field + ".pose", "rotation_deg", 3, Eigen::Vector3d::Zero()) * (M_PI / 180);
  pose.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                      .toRotationMatrix();
  return pose;
}

// A shape's meshes: one, or for a cylinder its smooth side and two flat caps.
std::vector<Mesh> shapeOf(const Fields& f, const json& s, const std::string& field) {
  if (!s.is_object()) f.fail(field, "must be an object");
  const std::string type = f.text(s, field, "type", "");
  try {
    if (type == "box") return {box(f.vector(s, field, "size", 3, {}, true).cast<float>())};
    if (type == "stairs") {
      const double steps = f.number(s, field, "steps", 3);
      if (steps < 1 || steps > 100 || steps != std::floor(steps)) f.fail(field + ".steps", "must be a whole number in [1, 100]");
      return {stairs(int(steps), float(f.positive(s, field, "width", 0.8)), float(f.positive(s, field, "rise", 0.15)),
                     float(f.positive(s, field, "run", 0.3)))};
    }
    if (type == "cylinder") {
      const auto r = float(f.positive(s, field, "radius", 0, true)), h = float(f.positive(s, field, "height", 0, true));
      const double segments = f.number(s, field, "segments", 32);
      if (segments < 3 || segments > 1024) f.fail(field + ".segments", "must be in [3, 1024]");
      return {cylinderSide({0, 0, 0}, {0, 0, h}, r, int(segments)), disc({0, 0, 0}, {0, 1, 0}, {1, 0, 0}, r, int(segments)),
              disc({0, 0, h}, {1, 0, h}, {0, 1, h}, r, int(segments))};
    }
    if (type == "plane") {
      const Eigen::Vector2f size = f.vector(s, field, "size", 2, {}, true).cast<float>();
      if (!(size.minCoeff() > 0)) f.fail(field + ".size", "must be positive");
      Mesh m;
      appendPolygon(m, {{-size.x() / 2, -size.y() / 2, 0}, {size.x() / 2, -size.y() / 2, 0}, {size.x() / 2, size.y() / 2, 0},
                        {-size.x() / 2, size.y() / 2, 0}});
      return {m};
    }
  } catch (const InputError&) {
    throw;
  } catch (const Error& e) {
    f.fail(field, e.what());
  }
  f.fail(field + ".type", "unknown shape '" + type + "' (box, stairs, cylinder or plane)");
}

}  // namespace

int Scene::findObject(const std::string& name) const {
  for (std::size_t i = 0; i < objects.size(); ++i)
    if (objects[i].name == name) return int(i);
  return -1;
}

Bounds Scene::bounds() const {
  Bounds b;
  for (const SceneObject& o : objects) {
    const Bounds mb = models[std::size_t(o.model)].bounds();
    if (mb.empty) continue;
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3d p((corner & 1) ? mb.max.x() : mb.min.x(), (corner & 2) ? mb.max.y() : mb.min.y(),
                              (corner & 4) ? mb.max.z() : mb.min.z());
      b.add((o.world_T_object * p).cast<float>());
    }
  }
  return b;
}

Scene parseScene(const std::string& text, const std::string& source, const std::string& base_dir) {
  json root;
  try {
    root = json::parse(text);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for a number past a double's range
    throw ParseError(source, 0, std::string("not valid JSON: ") + e.what());
  }
  const Fields f(source);
  if (!root.is_object() || !root.contains("objects") || !root.at("objects").is_array() || root.at("objects").empty())
    f.fail("objects", "must be a non-empty array");
  Scene scene;
  scene.source = source;
  for (std::size_t i = 0; i < root.at("objects").size(); ++i) {
    const json& o = root.at("objects")[i];
    const std::string field = "objects[" + std::to_string(i) + "]";
    if (!o.is_object()) f.fail(field, "must be an object");
    SceneObject obj;
    obj.name = f.text(o, field, "name", "object" + std::to_string(i));
    if (scene.findObject(obj.name) >= 0) f.fail(field + ".name", "'" + obj.name + "' is used twice");
    obj.id = std::uint32_t(i + 1);
    obj.world_T_object = poseOf(f, o, field);
    obj.tracked = f.flag(o, field, "tracked", true);
    Model model;
    if (int(o.contains("model")) + int(o.contains("shape")) + int(o.contains("parts")) != 1)
      f.fail(field, "needs exactly one of 'model', 'shape' and 'parts'");
    if (o.contains("parts")) {  // a composite: shapes at poses within the object
      const json& parts = o.at("parts");
      if (!parts.is_array() || parts.empty()) f.fail(field + ".parts", "must be a non-empty array");
      model.source = source;
      Node whole;
      whole.name = obj.name;
      model.nodes.push_back(whole);
      for (std::size_t k = 0; k < parts.size(); ++k) {
        const std::string pfield = field + ".parts[" + std::to_string(k) + "]";
        if (!parts[k].is_object() || !parts[k].contains("shape")) f.fail(pfield, "needs a 'shape'");
        Node node;
        node.name = f.text(parts[k], pfield, "name", obj.name + "_" + std::to_string(k));
        node.parent = 0;
        node.local = poseOf(f, parts[k], pfield).cast<float>();
        for (Mesh& mesh : shapeOf(f, parts[k].at("shape"), pfield + ".shape")) {
          mesh.name = node.name;
          node.meshes.push_back(int(model.meshes.size()));
          model.meshes.push_back(std::move(mesh));
        }
        model.nodes.push_back(std::move(node));
      }
    } else if (o.contains("model")) {
      std::filesystem::path file(f.text(o, field, "model", ""));
      if (file.is_relative()) file = std::filesystem::path(base_dir) / file;
      model = loadModel(file.string());
    } else {
      model.source = source;
      Node node;
      node.name = obj.name;
      for (Mesh& mesh : shapeOf(f, o.at("shape"), field + ".shape")) {
        mesh.name = obj.name;
        node.meshes.push_back(int(model.meshes.size()));
        model.meshes.push_back(std::move(mesh));
      }
      model.nodes.push_back(node);
    }
    if (o.contains("material")) {
      const json& m = o.at("material");
      const std::string mfield = field + ".material";
      if (!m.is_object()) f.fail(mfield, "must be an object");
      Material mat;
      mat.name = obj.name;
      const Eigen::Vector3d colour = f.vector(m, mfield, "colour", 3, Eigen::Vector3d(1, 1, 1));
      if (!(colour.minCoeff() >= 0 && colour.maxCoeff() <= 1)) f.fail(mfield + ".colour", "components must be in [0, 1]");
      mat.base_color = Eigen::Vector4f(float(colour.x()), float(colour.y()), float(colour.z()), 1);
      float metres_per_tile = 1;
      bool distinct_axes = false;
      if (m.contains("texture")) {
        const json& t = m.at("texture");
        const std::string tfield = mfield + ".texture";
        if (!t.is_object()) f.fail(tfield, "must be an object");
        TextureSpec spec;
        spec.type = f.text(t, tfield, "type", spec.type);
        spec.size = int(f.positive(t, tfield, "size", spec.size));
        spec.cells = int(f.positive(t, tfield, "cells", spec.cells));
        spec.seed = unsigned(f.number(t, tfield, "seed", spec.seed));
        spec.colour = f.vector(t, tfield, "colour", 3, spec.colour.cast<double>()).cast<float>();
        spec.colour2 = f.vector(t, tfield, "colour2", 3, spec.colour2.cast<double>()).cast<float>();
        metres_per_tile = float(f.positive(t, tfield, "metres_per_tile", 1));
        distinct_axes = f.flag(t, tfield, "distinct_faces", false);
        model.textures.push_back(proceduralTexture(spec, source + ": " + tfield));
        mat.texture = int(model.textures.size() - 1);
      }
      model.materials.push_back(mat);
      for (Mesh& mesh : model.meshes) {
        mesh.material = int(model.materials.size() - 1);
        if (mat.texture >= 0) planarUvs(mesh, metres_per_tile, distinct_axes);
      }
    }
    obj.model = int(scene.models.size());
    scene.models.push_back(std::move(model));
    scene.objects.push_back(std::move(obj));
  }
  return scene;
}

Scene loadScene(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ParseError(path, 0, "cannot be opened");
  std::stringstream s;
  s << in.rdbuf();
  return parseScene(s.str(), path, std::filesystem::path(path).parent_path().string());
}

}  // namespace sensable::render
