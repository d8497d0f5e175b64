#pragma once
// Scenes: models placed in a world frame (z up, metres), read from a small JSON
// format. Each object is a model file or a generated shape, with a pose, a material
// (colour and procedural texture) and an id for object-id renders and ground truth.
//
//   {"objects": [
//     {"name": "stairs",
//      "shape": {"type": "stairs", "steps": 3, "width": 0.8, "rise": 0.15, "run": 0.3},
//      "pose": {"translation": [1.5, 0, 0], "rotation_deg": [0, 0, 90]},
//      "material": {"colour": [1, 1, 1],
//                   "texture": {"type": "brick", "cells": 8, "metres_per_tile": 0.5}}},
//     {"name": "cube", "model": "cube.cao", "pose": {"translation": [0, 0, 0.8]}}]}
//
// Instead of "shape" or "model", "parts" lists shapes, each with its own pose in the
// object's frame (a door frame, a table).
// Shapes: box (size [x, y, z]), stairs (steps, width, rise, run), cylinder (radius,
// height, segments), plane (size [x, y]). Boxes, cylinders and planes stand on z = 0
// centred in x and y; stairs climb along +x from x = 0. Model paths are relative to
// the scene file. rotation_deg is roll, pitch, yaw about x, y, z (applied z, y, x).
// "tracked": false leaves an object out of the ground truth (clutter, occluders).
// A texture's "distinct_faces": true starts faces along different axes at different
// places in the tile (a printed carton), instead of all at the tile's origin.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>
#include <vector>

#include "engine/render/model.h"

namespace sensable::render {

struct SceneObject {
  std::string name;
  int model = 0;  // index into Scene::models
  Eigen::Isometry3d world_T_object = Eigen::Isometry3d::Identity();
  std::uint32_t id = 1;  // 1, 2, ... in file order
  bool tracked = true;
};

struct Scene {
  std::string source;
  std::vector<Model> models;
  std::vector<SceneObject> objects;
  int findObject(const std::string& name) const;
  // Bounds of every object in the world frame.
  Bounds bounds() const;
};

// Throws ParseError for malformed JSON and InputError naming the field otherwise.
Scene loadScene(const std::string& path);
Scene parseScene(const std::string& json_text, const std::string& source, const std::string& base_dir);

}  // namespace sensable::render
