// ViSP's .cao model format, version 1 (vpMbTracker::loadModel's grammar):
//   V1
//   load("other.cao")          optional includes, relative to this file
//   N  then N points           x y z
//   L  then L lines            p1 p2 [attributes]
//   F  then F faces of lines   n l1 .. ln [attributes]
//   P  then P faces of points  n p1 .. pn [attributes]
//   C  then C cylinders        p1 p2 radius [attributes]       (optional section)
//   K  then K circles          radius centre p1 p2 [attributes] (optional section)
// '#' starts a comment; attributes are key=value on the same line (name=..., useLod=...).
#include <cctype>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "engine/core/error.h"
#include "engine/render/model_loaders.h"
#include "engine/render/shapes.h"
#include "engine/render/token_cursor.h"

namespace sensable::render {
namespace {

std::vector<Token> tokenize(const std::string& path, std::istream& in) {
  std::vector<Token> tokens;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    std::size_t i = 0;
    while (i < line.size()) {
      const char c = line[i];
      if (c == '#') break;
      if (std::isspace(static_cast<unsigned char>(c))) {
        ++i;
        continue;
      }
      std::string text;
      while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i])) && line[i] != '#') {
        if (line[i] == '"') {  // a quoted part (attribute value or load path) may hold spaces
          const std::size_t end = line.find('"', i + 1);
          if (end == std::string::npos) throw ParseError(path, number, "unterminated quote");
          text += line.substr(i, end - i + 1);
          i = end + 1;
        } else {
          text += line[i++];
        }
      }
      tokens.push_back({text, number});
    }
  }
  return tokens;
}

class CaoReader : public TokenCursor {
 public:
  using TokenCursor::TokenCursor;

  double number(const char* what) {
    const Token& t = take(what);
    const auto v = parseNumber(t.text);
    if (!v) failAt(t, std::string("expected ") + what + ", got '" + t.text + "'");
    return *v;
  }

  long integer(const char* what, long min, long max) {
    const Token& t = take(what);
    const auto v = parseInteger(t.text);
    if (!v) failAt(t, std::string("expected ") + what + ", got '" + t.text + "'");
    if (*v < min || *v > max)
      failAt(t, std::string(what) + " " + std::to_string(*v) + " is out of range [" + std::to_string(min) + ", " +
                    std::to_string(max) + "]");
    return *v;
  }

  // key=value tokens left on the line of the token just read.
  Attributes attributes() {
    Attributes out;
    const int line_of_item = previous().line;
    while (!atEnd() && peek().line == line_of_item) {
      const Token& t = take("an attribute");
      const std::size_t eq = t.text.find('=');
      if (eq == std::string::npos || eq == 0)
        failAt(t, "expected key=value after the item, got '" + t.text + "'");
      std::string value = t.text.substr(eq + 1);
      if (value.size() >= 2 && value.front() == '"' && value.back() == '"') value = value.substr(1, value.size() - 2);
      out[t.text.substr(0, eq)] = value;
    }
    return out;
  }

  // A section's item count; absent (end of file) for the optional last sections.
  long count(const char* what, bool optional) {
    if (optional && atEnd()) return 0;
    return integer(what, 0, 10'000'000);
  }
};

// The polygon a face of lines encloses: consecutive lines share a point.
std::vector<std::uint32_t> chainLines(CaoReader& r, const std::vector<std::pair<std::uint32_t, std::uint32_t>>& lines,
                                      const std::vector<long>& face_lines) {
  std::vector<std::uint32_t> loop;
  auto [a, b] = lines[static_cast<std::size_t>(face_lines[0])];
  if (face_lines.size() > 1) {
    const auto [c, d] = lines[static_cast<std::size_t>(face_lines[1])];
    if (a == c || a == d) std::swap(a, b);  // start so that the first line ends where the second begins
  }
  loop.push_back(a);
  std::uint32_t at = b;
  for (std::size_t k = 1; k < face_lines.size(); ++k) {
    const auto [c, d] = lines[static_cast<std::size_t>(face_lines[k])];
    loop.push_back(at);
    if (c == at) at = d;
    else if (d == at) at = c;
    else r.fail("line " + std::to_string(face_lines[k]) + " of the face does not continue the previous one");
  }
  if (at != loop.front()) r.fail("the face's lines do not close");
  return loop;
}

std::string partName(const Attributes& attributes, const std::string& fallback) {
  const auto it = attributes.find("name");
  return it != attributes.end() && !it->second.empty() ? it->second : fallback;
}

// Adds `mesh` to the model, on its own child node when the format named it.
void addMesh(Model& model, int parent, Mesh mesh, bool named) {
  const int index = static_cast<int>(model.meshes.size());
  model.meshes.push_back(std::move(mesh));
  if (!named) {
    model.nodes[static_cast<std::size_t>(parent)].meshes.push_back(index);
    return;
  }
  Node node;
  node.name = model.meshes.back().name;
  node.parent = parent;
  node.meshes.push_back(index);
  model.nodes.push_back(std::move(node));
}

void readBody(Model& model, CaoReader& r, const std::string& path, const LoadOptions& options, int root) {
  const long point_count = r.count("the number of points", false);
  std::vector<Eigen::Vector3f> points;
  for (long i = 0; i < point_count; ++i) {
    const double x = r.number("a point's x"), y = r.number("a point's y"), z = r.number("a point's z");
    points.emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
  }
  const long last_point = point_count - 1;

  const long line_count = r.count("the number of lines", false);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> lines;
  for (long i = 0; i < line_count; ++i) {
    const auto a = static_cast<std::uint32_t>(r.integer("a point index", 0, last_point));
    const auto b = static_cast<std::uint32_t>(r.integer("a point index", 0, last_point));
    Segment s{points[a], points[b], {}, r.attributes()};
    s.name = partName(s.attributes, "");
    lines.emplace_back(a, b);
    model.nodes[static_cast<std::size_t>(root)].segments.push_back(static_cast<int>(model.segments.size()));
    model.segments.push_back(std::move(s));
  }

  Mesh faces;
  faces.name = model.nodes[static_cast<std::size_t>(root)].name + "_faces";
  auto add_face = [&](const std::vector<std::uint32_t>& loop, const Attributes& attributes, int face_line) {
    std::vector<Eigen::Vector3f> polygon;
    for (std::uint32_t p : loop) polygon.push_back(points[p]);
    try {
      if (attributes.count("name")) {
        Mesh part;
        part.name = attributes.at("name");
        part.attributes = attributes;
        appendPolygon(part, polygon);
        addMesh(model, root, std::move(part), true);
      } else {
        appendPolygon(faces, polygon);
      }
    } catch (const ParseError&) {
      throw;
    } catch (const Error& e) {
      throw ParseError(path, face_line, e.what());
    }
  };

  const long faces_of_lines = r.count("the number of faces of lines", false);
  for (long i = 0; i < faces_of_lines; ++i) {
    const long n = r.integer("the number of lines of a face", 3, 100000);
    const int face_line = r.line();
    std::vector<long> face_lines;
    for (long k = 0; k < n; ++k) face_lines.push_back(r.integer("a line index", 0, line_count - 1));
    const Attributes attributes = r.attributes();
    add_face(chainLines(r, lines, face_lines), attributes, face_line);
  }
  const long faces_of_points = r.count("the number of faces of points", false);
  for (long i = 0; i < faces_of_points; ++i) {
    const long n = r.integer("the number of points of a face", 3, 100000);
    const int face_line = r.line();
    std::vector<std::uint32_t> loop;
    for (long k = 0; k < n; ++k) loop.push_back(static_cast<std::uint32_t>(r.integer("a point index", 0, last_point)));
    const Attributes attributes = r.attributes();
    add_face(loop, attributes, face_line);
  }
  if (!faces.indices.empty()) addMesh(model, root, std::move(faces), false);

  const long cylinders = r.count("the number of cylinders", true);
  for (long i = 0; i < cylinders; ++i) {
    const int item_line = r.line();
    const auto a = static_cast<std::size_t>(r.integer("a point index", 0, last_point));
    const auto b = static_cast<std::size_t>(r.integer("a point index", 0, last_point));
    const double radius = r.number("a cylinder radius");
    const Attributes attributes = r.attributes();
    try {
      Mesh m = cylinderSide(points[a], points[b], static_cast<float>(radius), options.curve_segments);
      m.name = partName(attributes, "cylinder" + std::to_string(i));
      m.attributes = attributes;
      addMesh(model, root, std::move(m), true);
    } catch (const Error& e) {
      throw ParseError(path, item_line, e.what());
    }
  }
  const long circles = r.count("the number of circles", true);
  for (long i = 0; i < circles; ++i) {
    const int item_line = r.line();
    const double radius = r.number("a circle radius");
    const auto c = static_cast<std::size_t>(r.integer("a point index", 0, last_point));
    const auto p1 = static_cast<std::size_t>(r.integer("a point index", 0, last_point));
    const auto p2 = static_cast<std::size_t>(r.integer("a point index", 0, last_point));
    const Attributes attributes = r.attributes();
    try {
      Mesh m = disc(points[c], points[p1], points[p2], static_cast<float>(radius), options.curve_segments);
      m.name = partName(attributes, "circle" + std::to_string(i));
      m.attributes = attributes;
      addMesh(model, root, std::move(m), true);
    } catch (const Error& e) {
      throw ParseError(path, item_line, e.what());
    }
  }
  if (!r.atEnd()) r.fail("unexpected '" + r.peek().text + "' after the last section");
}

void loadInto(Model& model, const std::string& path, const LoadOptions& options, std::set<std::string>& open_files,
              int parent) {
  std::ifstream in(path);
  if (!in) throw ParseError(path, 0, "cannot be opened");
  const std::string key = std::filesystem::weakly_canonical(path).string();
  if (!open_files.insert(key).second) throw ParseError(path, 0, "includes itself through load()");
  CaoReader r(path, tokenize(path, in));
  if (r.atEnd()) r.fail("is empty");
  const Token& version = r.take("the version");
  if (version.text != "V1") throw ParseError(path, version.line, "expected the version line 'V1', got '" + version.text + "'");

  Node root;
  root.name = std::filesystem::path(path).stem().string();
  root.parent = parent;
  const int root_index = static_cast<int>(model.nodes.size());
  model.nodes.push_back(std::move(root));
  while (!r.atEnd() && r.peek().text.rfind("load(", 0) == 0) {
    const Token& t = r.take("load()");
    const std::size_t open = t.text.find('"'), close = t.text.rfind('"');
    if (open == std::string::npos || close <= open || t.text.back() != ')')
      throw ParseError(path, t.line, "expected load(\"file.cao\"), got '" + t.text + "'");
    std::filesystem::path included(t.text.substr(open + 1, close - open - 1));
    if (included.is_relative()) included = std::filesystem::path(path).parent_path() / included;
    if (!std::ifstream(included))
      throw ParseError(path, t.line, "load(\"" + included.string() + "\"): the file cannot be opened");
    loadInto(model, included.string(), options, open_files, root_index);
  }
  readBody(model, r, path, options, root_index);
  open_files.erase(key);
}

}  // namespace

Model loadCao(const std::string& path, const LoadOptions& options) {
  Model model;
  model.source = path;
  std::set<std::string> open_files;
  loadInto(model, path, options, open_files, -1);
  return model;
}

}  // namespace sensable::render
