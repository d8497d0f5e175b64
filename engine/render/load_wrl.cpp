// VRML97 (.wrl) as model files use it, the format of the thesis's models: grouping
// nodes (Group, Transform and the like), Shape with an IndexedFaceSet geometry
// (coord, coordIndex, texCoord, texCoordIndex, ccw) and an Appearance (Material
// diffuseColor, ImageTexture url). DEF/USE are honoured; PROTO, ROUTE and scripts are
// refused, as are geometry nodes other than IndexedFaceSet.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "engine/core/error.h"
#include "engine/render/model_loaders.h"
#include "engine/render/shapes.h"
#include "engine/render/token_cursor.h"

namespace sensable::render {
namespace {

std::vector<Token> tokenize(const std::string& path, const std::string& text) {
  std::vector<Token> tokens;
  int line = 1;
  std::size_t i = 0;
  auto is_break = [](char c) {
    return std::isspace(static_cast<unsigned char>(c)) || c == ',' || c == '{' || c == '}' || c == '[' || c == ']' ||
           c == '#' || c == '"';
  };
  while (i < text.size()) {
    const char c = text[i];
    if (c == '\n') ++line;
    if (std::isspace(static_cast<unsigned char>(c)) || c == ',') {
      ++i;
    } else if (c == '#') {
      while (i < text.size() && text[i] != '\n') ++i;
    } else if (c == '{' || c == '}' || c == '[' || c == ']') {
      tokens.push_back({std::string(1, c), line, false});
      ++i;
    } else if (c == '"') {
      const int start_line = line;
      std::string s;
      for (++i; i < text.size() && text[i] != '"'; ++i) {
        if (text[i] == '\\' && i + 1 < text.size()) ++i;
        if (text[i] == '\n') ++line;
        s += text[i];
      }
      if (i >= text.size()) throw ParseError(path, start_line, "unterminated string");
      ++i;
      tokens.push_back({s, start_line, true});
    } else {
      std::string s;
      while (i < text.size() && !is_break(text[i])) s += text[i++];
      tokens.push_back({s, line, false});
    }
  }
  return tokens;
}

struct VrmlNode;
struct Value {
  std::vector<double> numbers;
  std::vector<std::shared_ptr<const VrmlNode>> nodes;
  std::vector<std::string> strings;  // quoted strings and bare words (TRUE, FALSE)
  int line = 0;
};
struct VrmlNode {
  std::string type, def;
  int line = 0;
  std::map<std::string, Value> fields;
  const Value* field(const std::string& name) const {
    const auto it = fields.find(name);
    return it == fields.end() ? nullptr : &it->second;
  }
};

bool isNumber(const Token& t) {
  if (t.quoted || t.text.empty()) return false;
  const char c = t.text[0];
  return std::isdigit(static_cast<unsigned char>(c)) || c == '-' || c == '+' || c == '.';
}

class Parser : public TokenCursor {
 public:
  using TokenCursor::TokenCursor;

  std::vector<std::shared_ptr<const VrmlNode>> parseFile() {
    std::vector<std::shared_ptr<const VrmlNode>> roots;
    while (!atEnd()) roots.push_back(parseNode());
    return roots;
  }

 private:
  void expect(const char* symbol) {
    const Token& t = take(symbol);
    if (t.quoted || t.text != symbol) failAt(t, std::string("expected '") + symbol + "', got '" + t.text + "'");
  }

  std::shared_ptr<const VrmlNode> parseNode() {
    const Token& first = take("a node");
    if (first.quoted) failAt(first, "expected a node, got a string");
    if (first.text == "USE") {
      const Token& name = take("a DEF name");
      const auto it = defs_.find(name.text);
      if (it == defs_.end()) failAt(name, "USE of '" + name.text + "', which no DEF names before");
      return it->second;
    }
    std::string def;
    const Token* type = &first;
    if (first.text == "DEF") {
      def = take("a DEF name").text;
      type = &take("a node type");
    }
    if (type->text == "PROTO" || type->text == "EXTERNPROTO" || type->text == "ROUTE" || type->text == "Script")
      failAt(*type, type->text + " is not supported");
    if (!std::isupper(static_cast<unsigned char>(type->text[0]))) failAt(*type, "expected a node type, got '" + type->text + "'");
    auto node = std::make_shared<VrmlNode>();
    node->type = type->text;
    node->def = def;
    node->line = type->line;
    expect("{");
    if (++depth_ > 256) fail("nodes are nested too deeply");
    while (true) {
      if (atEnd()) throw ParseError(path(), node->line, node->type + " is not closed");
      if (!peek().quoted && peek().text == "}") break;
      const Token& name = take("a field name");
      if (name.quoted || !std::islower(static_cast<unsigned char>(name.text[0])))
        failAt(name, "expected a field name in " + node->type + ", got '" + name.text + "'");
      node->fields[name.text] = parseValue();
    }
    --depth_;
    take("'}'");
    if (!def.empty()) defs_[def] = node;
    return node;
  }

  void parseItem(Value& v) {
    const Token& t = peek();
    if (isNumber(t)) {
      take("a number");
      const auto x = parseNumber(t.text);
      if (!x) failAt(t, "malformed number '" + t.text + "'");
      v.numbers.push_back(*x);
    } else if (t.quoted) {
      v.strings.push_back(take("a string").text);
    } else if (t.text == "TRUE" || t.text == "FALSE" || t.text == "NULL") {
      v.strings.push_back(take("a value").text);
    } else if (t.text == "DEF" || t.text == "USE" || std::isupper(static_cast<unsigned char>(t.text[0]))) {
      v.nodes.push_back(parseNode());
    } else {
      fail("unexpected '" + t.text + "'");
    }
  }

  Value parseValue() {
    Value v;
    v.line = line();
    if (atEnd()) fail("file ends where a field value was expected");
    if (!peek().quoted && peek().text == "[") {
      take("'['");
      while (true) {
        if (atEnd()) throw ParseError(path(), v.line, "'[' is not closed");
        if (!peek().quoted && peek().text == "]") break;
        parseItem(v);
      }
      take("']'");
      return v;
    }
    parseItem(v);
    while (!v.numbers.empty() && !atEnd() && isNumber(peek())) parseItem(v);  // SFVec3f, SFRotation, ...
    return v;
  }

  int depth_ = 0;
  std::map<std::string, std::shared_ptr<const VrmlNode>> defs_;
};

class Builder {
 public:
  Builder(Model& model, std::string path) : model_(model), path_(std::move(path)) {}

  void walk(const VrmlNode& n, int parent) {
    static const char* kGroups[] = {"Group", "Transform", "Anchor", "Collision", "Billboard", "Switch", "LOD"};
    if (n.type == "Shape") return addShape(n, parent);
    if (std::find(std::begin(kGroups), std::end(kGroups), n.type) == std::end(kGroups)) return;  // lights, viewpoints...
    Node node;
    node.name = n.def.empty() ? n.type + std::to_string(model_.nodes.size()) : n.def;
    node.parent = parent;
    if (n.type == "Transform") node.local = transformOf(n);
    const int index = static_cast<int>(model_.nodes.size());
    model_.nodes.push_back(std::move(node));
    const char* children = n.type == "Switch" ? "choice" : (n.type == "LOD" ? "level" : "children");
    const Value* v = n.field(children);
    if (!v) return;
    if (n.type == "Switch") {
      const Value* which = n.field("whichChoice");
      const int choice = which && !which->numbers.empty() ? static_cast<int>(which->numbers[0]) : -1;
      if (choice >= 0 && static_cast<std::size_t>(choice) < v->nodes.size()) walk(*v->nodes[static_cast<std::size_t>(choice)], index);
      return;
    }
    if (n.type == "LOD") {  // the most detailed level only
      if (!v->nodes.empty()) walk(*v->nodes.front(), index);
      return;
    }
    for (const auto& child : v->nodes) walk(*child, index);
  }

 private:
  std::vector<double> numbers(const VrmlNode& n, const char* field, std::size_t count, std::vector<double> fallback) {
    const Value* v = n.field(field);
    if (!v) return fallback;
    if (v->numbers.size() != count)
      throw ParseError(path_, v->line, n.type + "." + field + " needs " + std::to_string(count) + " numbers");
    return v->numbers;
  }

  Eigen::Affine3f transformOf(const VrmlNode& n) {
    const auto t = numbers(n, "translation", 3, {0, 0, 0}), c = numbers(n, "center", 3, {0, 0, 0});
    const auto r = numbers(n, "rotation", 4, {0, 0, 1, 0}), s = numbers(n, "scale", 3, {1, 1, 1});
    const auto so = numbers(n, "scaleOrientation", 4, {0, 0, 1, 0});
    auto rotation = [&](const std::vector<double>& a) {
      const Eigen::Vector3f axis = Eigen::Vector3d(a[0], a[1], a[2]).cast<float>();
      if (axis.norm() == 0) return Eigen::AngleAxisf(0, Eigen::Vector3f::UnitZ());
      return Eigen::AngleAxisf(float(a[3]), axis.normalized());
    };
    const Eigen::Vector3f centre = Eigen::Vector3d(c[0], c[1], c[2]).cast<float>();
    Eigen::Affine3f m = Eigen::Affine3f::Identity();
    // VRML97: T * C * R * SR * S * -SR * -C
    m.translate(Eigen::Vector3d(t[0], t[1], t[2]).cast<float>() + centre);
    m.rotate(rotation(r));
    m.rotate(rotation(so));
    m.scale(Eigen::Vector3d(s[0], s[1], s[2]).cast<float>());
    m.rotate(rotation(so).inverse());
    m.translate(-centre);
    return m;
  }

  int materialOf(const VrmlNode& shape) {
    const Value* appearance = shape.field("appearance");
    if (!appearance || appearance->nodes.empty()) return -1;
    const VrmlNode& a = *appearance->nodes.front();
    Material m;
    m.name = a.def;
    if (const Value* mat = a.field("material"); mat && !mat->nodes.empty()) {
      const auto d = numbers(*mat->nodes.front(), "diffuseColor", 3, {0.8, 0.8, 0.8});
      const auto t = numbers(*mat->nodes.front(), "transparency", 1, {0});
      m.base_color = Eigen::Vector4f(float(d[0]), float(d[1]), float(d[2]), float(1 - t[0]));
    }
    if (const Value* tex = a.field("texture"); tex && !tex->nodes.empty() && tex->nodes.front()->type == "ImageTexture") {
      const Value* url = tex->nodes.front()->field("url");
      if (!url || url->strings.empty()) throw ParseError(path_, tex->line, "ImageTexture has no url");
      m.texture = loadTexture(url->strings.front(), url->line);
    }
    model_.materials.push_back(m);
    return static_cast<int>(model_.materials.size() - 1);
  }

  int loadTexture(const std::string& url, int line) {
    std::filesystem::path file(url);
    if (file.is_relative()) file = std::filesystem::path(path_).parent_path() / file;
    const cv::Mat bgra = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
    if (bgra.empty()) throw ParseError(path_, line, "texture '" + url + "' cannot be read");
    cv::Mat rgba;
    if (bgra.channels() == 1) cv::cvtColor(bgra, rgba, cv::COLOR_GRAY2RGBA);
    else if (bgra.channels() == 3) cv::cvtColor(bgra, rgba, cv::COLOR_BGR2RGBA);
    else cv::cvtColor(bgra, rgba, cv::COLOR_BGRA2RGBA);
    if (rgba.depth() != CV_8U) rgba.convertTo(rgba, CV_8U, 1.0 / 257);
    Texture t;
    t.name = url;
    t.width = rgba.cols;
    t.height = rgba.rows;
    t.rgba.assign(rgba.data, rgba.data + rgba.total() * 4);
    model_.textures.push_back(std::move(t));
    return static_cast<int>(model_.textures.size() - 1);
  }

  void addShape(const VrmlNode& shape, int parent) {
    const Value* geometry = shape.field("geometry");
    if (!geometry || geometry->nodes.empty()) return;
    const VrmlNode& g = *geometry->nodes.front();
    if (g.type != "IndexedFaceSet")
      throw ParseError(path_, g.line, "geometry " + g.type + " is not supported (only IndexedFaceSet)");
    const Value* coord = g.field("coord");
    if (!coord || coord->nodes.empty()) throw ParseError(path_, g.line, "IndexedFaceSet has no coord");
    const Value* point = coord->nodes.front()->field("point");
    if (!point || point->numbers.size() % 3 != 0)
      throw ParseError(path_, coord->line, "Coordinate.point needs three numbers per point");
    const Value* coord_index = g.field("coordIndex");
    if (!coord_index) throw ParseError(path_, g.line, "IndexedFaceSet has no coordIndex");
    std::vector<double> uvs;
    const Value* tex_index = g.field("texCoordIndex");
    if (const Value* tc = g.field("texCoord"); tc && !tc->nodes.empty()) {
      const Value* p = tc->nodes.front()->field("point");
      if (!p || p->numbers.size() % 2 != 0) throw ParseError(path_, tc->line, "TextureCoordinate.point needs two numbers per point");
      uvs = p->numbers;
    }
    const Value* ccw = g.field("ccw");
    const bool reversed = ccw && !ccw->strings.empty() && ccw->strings.front() == "FALSE";

    Mesh mesh;
    mesh.name = g.def.empty() ? (shape.def.empty() ? "shape" + std::to_string(model_.meshes.size()) : shape.def) : g.def;
    mesh.material = materialOf(shape);
    const std::size_t point_count = point->numbers.size() / 3, uv_count = uvs.size() / 2;
    std::vector<std::size_t> face, face_uv;
    const std::vector<double>& indices = coord_index->numbers;
    for (std::size_t i = 0; i <= indices.size(); ++i) {
      if (i < indices.size() && indices[i] >= 0) {
        const double k = indices[i];
        if (k != std::floor(k) || k >= double(point_count))
          throw ParseError(path_, coord_index->line, "coordIndex " + std::to_string(k) + " is not a point index");
        face.push_back(static_cast<std::size_t>(k));
        if (!uvs.empty()) {
          const double u = tex_index ? (i < tex_index->numbers.size() ? tex_index->numbers[i] : -2) : k;
          if (u < 0 || u >= double(uv_count) || u != std::floor(u))
            throw ParseError(path_, (tex_index ? tex_index : coord_index)->line, "texCoordIndex does not match coordIndex");
          face_uv.push_back(static_cast<std::size_t>(u));
        }
        continue;
      }
      if (face.empty()) continue;
      if (face.size() < 3) throw ParseError(path_, coord_index->line, "a face has fewer than three points");
      if (reversed) {
        std::reverse(face.begin(), face.end());
        std::reverse(face_uv.begin(), face_uv.end());
      }
      std::vector<Eigen::Vector3f> polygon;
      for (std::size_t p : face)
        polygon.emplace_back(float(point->numbers[3 * p]), float(point->numbers[3 * p + 1]), float(point->numbers[3 * p + 2]));
      try {
        appendPolygon(mesh, polygon);
      } catch (const Error& e) {
        throw ParseError(path_, coord_index->line, e.what());
      }
      for (std::size_t q : face_uv) mesh.uvs.emplace_back(float(uvs[2 * q]), float(uvs[2 * q + 1]));
      face.clear();
      face_uv.clear();
    }
    Node node;
    node.name = mesh.name;
    node.parent = parent;
    node.meshes.push_back(static_cast<int>(model_.meshes.size()));
    model_.meshes.push_back(std::move(mesh));
    model_.nodes.push_back(std::move(node));
  }

  Model& model_;
  std::string path_;
};

}  // namespace

Model loadWrl(const std::string& path, const LoadOptions&) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParseError(path, 0, "cannot be opened");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  if (text.rfind("#VRML V2.0", 0) != 0)
    throw ParseError(path, 1, "expected the VRML97 header '#VRML V2.0 utf8'");
  Parser parser(path, tokenize(path, text));
  const auto roots = parser.parseFile();
  Model model;
  model.source = path;
  Node root;
  root.name = std::filesystem::path(path).stem().string();
  model.nodes.push_back(root);
  Builder builder(model, path);
  for (const auto& n : roots) builder.walk(*n, 0);
  return model;
}

}  // namespace sensable::render
