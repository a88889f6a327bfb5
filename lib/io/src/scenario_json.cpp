#include "findpath/io/scenario_json.hpp"

#include "findpath/io/mesh_file.hpp"

#include "findpath/core/format.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

namespace findpath {

namespace {

using nlohmann::json;

std::string shown(const json& v) {
  std::string s = v.dump();
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return s;
}

std::string typeName(const json& v) {
  if (v.is_number()) return "a number";
  if (v.is_string()) return "a string";
  if (v.is_boolean()) return "a boolean";
  if (v.is_null()) return "null";
  if (v.is_array()) return "an array";
  return "an object";
}

// A value as an error shows it: its kind and itself ("a string \"4\"", "an array [1,2]"), or
// itself alone where that says both ("null", "true").
std::string described(const json& v) {
  if (v.is_null() || v.is_boolean()) return v.dump();
  return typeName(v) + " " + shown(v);
}

// A JSON value and where it sits in the file, for errors that name the field.
class Node {
 public:
  Node(const json& v, std::string path, const std::string& file)
      : v_(v), path_(std::move(path)), file_(file) {}

  [[noreturn]] void fail(const std::string& msg) const { throw ScenarioError(file_, path_, msg); }

  const std::string& path() const { return path_; }
  const json& raw() const { return v_; }

  // A member of an object; `required` members must be present.
  std::optional<Node> member(const char* key, bool required) const {
    auto it = v_.find(key);
    if (it == v_.end()) {
      if (required) {
        throw ScenarioError(file_, path_.empty() ? std::string(key) : path_ + "." + key,
                            "missing (required)");
      }
      return std::nullopt;
    }
    return Node(*it, path_.empty() ? std::string(key) : path_ + "." + key, file_);
  }
  Node at(const char* key) const { return *member(key, true); }

  void expectObject(std::initializer_list<const char*> keys) const {
    if (!v_.is_object()) fail("expected an object, got " + typeName(v_));
    for (const auto& item : v_.items()) {
      // A plain name, not a structured binding: clang 14 (the fuzzer's) cannot capture those.
      const std::string& key = item.key();
      if (std::find_if(keys.begin(), keys.end(), [&](const char* k) { return key == k; }) !=
          keys.end()) {
        continue;
      }
      const std::string best = nearestWord(key, std::vector<std::string>(keys.begin(), keys.end()));
      std::string msg = "unknown key \"" + key + "\"";
      if (!best.empty()) {
        msg += "; did you mean \"" + best + "\"?";
      } else {
        msg += " (expected one of:";
        for (const char* k : keys) msg += std::string(" ") + k;
        msg += ")";
      }
      throw ScenarioError(file_, path_.empty() ? key : path_ + "." + key, msg);
    }
  }

  Node element(size_t i) const { return Node(v_[i], path_ + "[" + std::to_string(i) + "]", file_); }

  std::vector<Node> array(bool nonEmpty) const {
    if (!v_.is_array()) fail("expected an array, got " + typeName(v_));
    if (nonEmpty && v_.empty()) fail("expected a non-empty array");
    std::vector<Node> out;
    for (size_t i = 0; i < v_.size(); ++i) out.push_back(element(i));
    return out;
  }

  std::string string(bool nonEmpty = true) const {
    if (!v_.is_string()) fail("expected a string, got " + described(v_));
    std::string s = v_.get<std::string>();
    if (nonEmpty && s.empty()) fail("expected a non-empty string");
    return s;
  }

  // A name of an object, a target, an obstacle or a view: any text on one line (it heads CSV
  // cells, labels and tables), so no control characters such as a line break or a tab.
  std::string name() const {
    const std::string s = string();
    if (std::any_of(s.begin(), s.end(),
                    [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; })) {
      fail(
          "expected a name on one line, without control characters (a line break, a tab): it "
          "heads CSV cells, labels and tables; got " +
          shown(v_));
    }
    return s;
  }

  double number() const {
    if (!v_.is_number()) fail("expected a number, got " + described(v_));
    const double d = v_.get<double>();
    if (!std::isfinite(d)) fail("expected a finite number, got " + shown(v_));
    return d;
  }
  double positive() const {
    const double d = number();
    if (!(d > 0.0)) fail("expected a positive number, got " + shown(v_));
    return d;
  }
  double nonNegative() const {
    const double d = number();
    if (!(d >= 0.0)) fail("expected a number >= 0, got " + shown(v_));
    return d;
  }

  Eigen::Vector3d vector3() const {
    if (!v_.is_array() || v_.size() != 3) {
      fail("expected an array of 3 numbers [x, y, z], got " + shown(v_));
    }
    Eigen::Vector3d out;
    for (int a = 0; a < 3; ++a) out(a) = element(a).number();
    return out;
  }

  template <class E>
  E choice(std::initializer_list<std::pair<const char*, E>> options) const {
    const std::string s = string();
    std::string names;
    for (auto& [name, value] : options) {
      if (s == name) return value;
      names +=
          names.empty() ? std::string("\"") + name + "\"" : std::string(" or \"") + name + "\"";
    }
    fail("expected " + names + ", got \"" + s + "\"");
  }

 private:
  const json& v_;
  std::string path_;
  const std::string& file_;
};

// What nlohmann's parser lets through or cannot place, found in the text itself: a key given
// twice in one object (the parser keeps the last), and a number too large for a double. Walks
// text that is otherwise valid JSON, keeping the JSON path and the line of every value.
class JsonScan {
 public:
  JsonScan(const std::string& text, const std::string& label) : t_(text), label_(label) {}

  void run() {
    value("");
    skip();
  }

 private:
  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw ScenarioError(label_, path, what);
  }
  void skip() {
    while (p_ < t_.size() && std::isspace(static_cast<unsigned char>(t_[p_]))) {
      if (t_[p_] == '\n') ++line_;
      ++p_;
    }
  }
  // A string token from its opening quote, with its escapes decoded (\uXXXX as UTF-8).
  std::string string() {
    std::string out;
    ++p_;
    while (p_ < t_.size() && t_[p_] != '"') {
      char c = t_[p_++];
      if (c != '\\' || p_ >= t_.size()) {
        out += c;
        continue;
      }
      c = t_[p_++];
      if (c == 'u' && p_ + 4 <= t_.size()) {
        const unsigned cp = static_cast<unsigned>(std::stoul(t_.substr(p_, 4), nullptr, 16));
        p_ += 4;
        if (cp < 0x80) {
          out += static_cast<char>(cp);
        } else if (cp < 0x800) {
          out += static_cast<char>(0xC0 | (cp >> 6));
          out += static_cast<char>(0x80 | (cp & 0x3F));
        } else {
          out += static_cast<char>(0xE0 | (cp >> 12));
          out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
          out += static_cast<char>(0x80 | (cp & 0x3F));
        }
      } else {
        const std::string from = "bfnrt", to = "\b\f\n\r\t";
        const size_t k = from.find(c);
        out += k == std::string::npos ? c : to[k];
      }
    }
    ++p_;
    return out;
  }
  void value(const std::string& path) {
    skip();
    if (p_ >= t_.size()) return;
    const char c = t_[p_];
    if (c == '{') {
      ++p_;
      std::map<std::string, int> seen;  // key -> line
      for (;;) {
        skip();
        if (p_ >= t_.size() || t_[p_] == '}') break;
        if (t_[p_] == ',') {
          ++p_;
          continue;
        }
        const int line = line_;
        const std::string key = string();
        const std::string at = path.empty() ? key : path + "." + key;
        const auto [it, fresh] = seen.emplace(key, line);
        if (!fresh) {
          fail(at, "the key \"" + key + "\" is given twice in one object (line " +
                       std::to_string(it->second) + " and line " + std::to_string(line) +
                       "); expected it once");
        }
        skip();
        ++p_;  // ':'
        value(at);
      }
      ++p_;
    } else if (c == '[') {
      ++p_;
      int index = 0;
      for (;;) {
        skip();
        if (p_ >= t_.size() || t_[p_] == ']') break;
        if (t_[p_] == ',') {
          ++p_;
          ++index;
          continue;
        }
        value(path + "[" + std::to_string(index) + "]");
      }
      ++p_;
    } else if (c == '"') {
      string();
    } else {
      const size_t start = p_;
      while (p_ < t_.size() && (std::isalnum(static_cast<unsigned char>(t_[p_])) || t_[p_] == '-' ||
                                t_[p_] == '+' || t_[p_] == '.')) {
        ++p_;
      }
      const std::string token = t_.substr(start, p_ - start);
      if (!token.empty() &&
          (std::isdigit(static_cast<unsigned char>(token[0])) || token[0] == '-')) {
        const double v = std::strtod(token.c_str(), nullptr);
        if (!std::isfinite(v)) {
          fail(path, "the number " + token + " at line " + std::to_string(line_) +
                         " is too large for a double; expected a finite number");
        }
      }
    }
  }

  const std::string& t_;
  const std::string& label_;
  size_t p_ = 0;
  int line_ = 1;
};

// "line L, column C" of a byte offset, for a parse error a person can find.
std::string lineColumn(const std::string& text, size_t offset) {
  offset = std::min(offset, text.size());
  int line = 1;
  size_t lineStart = 0;
  for (size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') ++line, lineStart = i + 1;
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(offset - lineStart + 1);
}

// A model mesh centred on its bounding box, its largest half-extent scaled to 1, so that it can
// be drawn at any object's radius.
MeshData normalisedModel(MeshData m) {
  const Eigen::RowVector3d lo = m.vertices.colwise().minCoeff(),
                           hi = m.vertices.colwise().maxCoeff();
  const double half = 0.5 * (hi - lo).maxCoeff();
  m.vertices = ((m.vertices.rowwise() - 0.5 * (lo + hi)) / (half > 0 ? half : 1.0)).eval();
  return m;
}

ObjectSpec readObject(const Node& o, int index, const std::filesystem::path& base) {
  o.expectObject({"name", "position", "velocity", "radius", "mass", "target", "convergence",
                  "model", "max_speed", "max_acceleration"});
  ObjectSpec spec;
  spec.name = o.at("name").name();
  spec.position = o.at("position").vector3();
  spec.velocity =
      o.member("velocity", false) ? o.at("velocity").vector3() : Eigen::Vector3d::Zero();
  spec.radius = o.at("radius").positive();
  if (auto m = o.member("mass", false)) spec.mass = m->positive();
  if (auto v = o.member("max_speed", false)) spec.maxSpeed = v->positive();
  if (auto a = o.member("max_acceleration", false)) spec.maxAcceleration = a->positive();
  const Node t = o.at("target");
  t.expectObject({"name", "center", "radius"});
  spec.target.name =
      t.member("name", false) ? t.at("name").name() : "T" + std::to_string(index + 1);
  spec.target.center = t.at("center").vector3();
  spec.target.radius = t.at("radius").positive();
  const Node c = o.at("convergence");
  if (c.raw().is_number()) {
    spec.convergence = Eigen::Vector3d::Constant(c.positive());
  } else if (c.raw().is_array() && c.raw().size() == 3) {
    for (int a = 0; a < 3; ++a) spec.convergence(a) = c.element(a).positive();
  } else {
    c.fail("expected a positive number or [rho, gamma, upsilon], got " + shown(c.raw()));
  }
  if (auto m = o.member("model", false)) {
    spec.modelFile = m->string();
    try {
      spec.model = normalisedModel(loadMesh(base / spec.modelFile));
    } catch (const MeshError& e) {
      m->fail(spec.modelFile + ": " + e.what());
    }
  }
  return spec;
}

// The bounds of checkScenarioRanges, field by field.
class RangeCheck {
 public:
  RangeCheck(const Scenario& sc, const std::string& file) : file_(file) {
    // The scene's size: its largest coordinate or radius (what its positions must resolve).
    auto grow = [&](const Eigen::Vector3d& p) {
      if (p.allFinite()) size_ = std::max(size_, p.cwiseAbs().maxCoeff());
    };
    for (const ObjectSpec& o : sc.objects) {
      grow(o.position), grow(o.target.center);
      size_ = std::max({size_, o.radius, o.target.radius});
    }
    for (const ObstacleSpec& o : sc.obstacles) {
      if (!o.isMesh()) {
        grow(o.center);
        size_ = std::max(size_, o.radius);
      } else if (o.mesh.vertices.allFinite() && o.mesh.vertices.size() > 0) {
        size_ = std::max(size_, o.mesh.vertices.cwiseAbs().maxCoeff());
      }
    }
    if (!std::isfinite(size_)) size_ = 0.0;
  }

  // A coordinate, a velocity, an angle: any sign, its magnitude bounded.
  void any(double v, const std::string& field, const std::string& what = "a number") const {
    if (!(std::abs(v) <= kLargestNumber)) {
      fail(field, "expected " + what + " within [-1e50, 1e50], got " + shortestNumber(v) + why());
    }
  }
  void any(const Eigen::Vector3d& v, const std::string& field) const {
    for (int a = 0; a < 3; ++a) any(v(a), field + "[" + std::to_string(a) + "]");
  }
  // A gain, a mass, a time: > 0 (or 0 where `zero` allows it), and bounded both ways.
  void quantity(double v, const std::string& field, bool zero = false) const {
    if (zero && v == 0.0) return;
    if (!(v >= kSmallestNumber && v <= kLargestNumber)) {
      fail(field, std::string("expected ") + (zero ? "0 or " : "") +
                      "a number within [1e-50, 1e50], got " + shortestNumber(v) + why());
    }
  }
  // A limit: a quantity, or 0 for none, which a file says by leaving the key out (it refuses 0).
  void limit(double v, const std::string& field) const {
    if (v == 0.0) return;
    if (!(v >= kSmallestNumber && v <= kLargestNumber)) {
      fail(field, "expected a number within [1e-50, 1e50] (or none, for no limit), got " +
                      shortestNumber(v) + why());
    }
  }
  // A length: a quantity that the scene's coordinates also resolve.
  void length(double v, const std::string& field) const {
    quantity(v, field);
    const double least = kSmallestShare * size_;
    if (v < least) {
      fail(field, "expected at least " + formatNumber(least, 3) + " (1e-12 of the scene's size, " +
                      formatNumber(size_, 3) + "), got " + shortestNumber(v) +
                      ": a double resolves the scene's coordinates to about " +
                      formatNumber(2.2e-16 * size_, 2) +
                      ", and a smaller length is lost in the rounding of every move and distance");
    }
  }

 private:
  static std::string why() {
    return ": findpath multiplies a few of a scenario's numbers together (squares of lengths, "
           "gains "
           "times those, a mass times an acceleration), and the products must stay within a "
           "double's range (about 1e-308 to 1e308)";
  }
  [[noreturn]] void fail(const std::string& field, const std::string& msg) const {
    throw ScenarioError(file_, field, msg);
  }
  const std::string& file_;
  double size_ = 0.0;
};

// Calls f(item, path) for each item of one of a scenario's lists, path its field ("objects[2]").
template <class T, class F>
void eachIn(const std::vector<T>& items, const char* list, F&& f) {
  for (size_t k = 0; k < items.size(); ++k) {
    f(items[k], std::string(list) + "[" + std::to_string(k) + "]");
  }
}

}  // namespace

void checkScenarioRanges(const Scenario& sc, const std::string& file) {
  const RangeCheck check(sc, file);
  // Coordinates first: the scene's size, against which the lengths are then checked, is theirs.
  eachIn(sc.objects, "objects", [&](const ObjectSpec& o, const std::string& f) {
    check.any(o.position, f + ".position");
    check.any(o.velocity, f + ".velocity");
    check.any(o.target.center, f + ".target.center");
  });
  eachIn(sc.obstacles, "obstacles", [&](const ObstacleSpec& o, const std::string& f) {
    if (!o.isMesh()) {
      check.any(o.center, f + ".center");
      return;
    }
    check.any(o.position, f + ".position");
    check.any(o.rotation, f + ".rotation");
    for (int a = 0; a < 3; ++a) check.quantity(o.scale(a), f + ".scale");
    check.any(o.mesh.vertices.cwiseAbs().maxCoeff(), f + ".scale",
              "the mesh's coordinates (after its position, rotation and scale)");
  });
  eachIn(sc.views, "views", [&](const ViewSpec& v, const std::string& f) {
    check.any(v.eye, f + ".eye");
    check.any(v.lookAt, f + ".look_at");
  });
  check.quantity(sc.duration, "duration");
  check.quantity(sc.step, "step");
  check.quantity(sc.alpha, "alpha", true);
  check.quantity(sc.beta, "beta", true);
  eachIn(sc.objects, "objects", [&](const ObjectSpec& o, const std::string& f) {
    check.length(o.radius, f + ".radius");
    check.quantity(o.mass, f + ".mass");
    check.length(o.target.radius, f + ".target.radius");
    const bool one = o.convergence.minCoeff() == o.convergence.maxCoeff();
    for (int a = 0; a < 3; ++a) {
      check.quantity(o.convergence(a),
                     f + ".convergence" + (one ? std::string() : "[" + std::to_string(a) + "]"));
    }
  });
  eachIn(sc.obstacles, "obstacles", [&](const ObstacleSpec& o, const std::string& f) {
    check.length(o.isMesh() ? o.coverRadius : o.radius,
                 f + (o.isMesh() ? ".cover_radius" : ".radius"));
  });
  eachIn(sc.pairs, "pairs", [&](const PairOverride& p, const std::string& f) {
    check.quantity(p.value,
                   f + (p.parameter == PairOverride::Parameter::Alpha ? ".alpha" : ".beta"), true);
  });
  if (sc.interactionRange != 0.0) check.length(sc.interactionRange, "interaction_range");
  check.quantity(sc.gyroscopic, "gyroscopic", true);
  // A top speed squared and to the fourth power (the velocity barrier's eta) stay finite
  // within the quantities' range.
  check.limit(sc.maxSpeed, "max_speed");
  check.limit(sc.maxAcceleration, "max_acceleration");
  eachIn(sc.objects, "objects", [&](const ObjectSpec& o, const std::string& f) {
    check.limit(o.maxSpeed, f + ".max_speed");
    check.limit(o.maxAcceleration, f + ".max_acceleration");
  });
}

namespace {

// What a common slip at byte `at` of a malformed file is, in a sentence (empty if none is seen):
// JSON has no NaN, Infinity, comments or single quotes, which other formats allow.
std::string jsonHint(const std::string& text, size_t at) {
  if (at >= text.size()) return "";
  auto letter = [&](size_t k) { return std::isalpha(static_cast<unsigned char>(text[k])) != 0; };
  size_t begin = at, end = at;
  while (begin > 0 && letter(begin - 1)) --begin;
  while (end < text.size() && letter(end)) ++end;
  std::string word = text.substr(begin, end - begin);
  for (char& c : word) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (word == "nan" || word == "inf" || word == "infinity")
    return " (JSON has no NaN or Infinity: every number of a scenario is a finite one)";
  if (text[at] == '/') return " (JSON has no comments: a scenario's \"description\" holds text)";
  if (text[at] == '\'') return " (JSON's strings and keys take double quotes)";
  return "";
}

}  // namespace

Scenario parseScenario(const std::string& text, const std::string& label,
                       const std::filesystem::path& base) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    std::string what = e.what();
    // nlohmann's message reads "[json.exception.parse_error.101] parse error at line 1, column
    // 9: syntax error while parsing value - invalid literal; last read: '[N'"; keep its
    // explanation (after the position's colon, not the last one: the text it echoes may hold
    // one) and give the position ourselves.
    const size_t at = what.find("column");
    const size_t colon = what.find(": ", at == std::string::npos ? 0 : at);
    const std::string reason = colon == std::string::npos ? what : what.substr(colon + 2);
    const size_t where = e.byte == 0 ? 0 : std::min<size_t>(e.byte - 1, text.size());
    throw ScenarioError(
        label, "",
        "malformed JSON at " + lineColumn(text, where) + ": " + reason + jsonHint(text, where));
  } catch (const json::exception& e) {
    // A number too large for a double has no position in nlohmann's report: find it.
    JsonScan(text, label).run();
    const std::string what = e.what();
    throw ScenarioError(label, "", "malformed JSON: " + what.substr(what.find(']') + 2));
  }
  // Duplicate keys: nlohmann keeps the last one silently.
  JsonScan(text, label).run();
  const Node root(doc, "", label);
  root.expectObject({"schema", "name", "description", "duration", "step", "alpha", "beta",
                     "objects", "obstacles", "pairs", "controller", "avoidance", "views",
                     "targets_avoided", "interaction_range", "integrator", "gyroscopic",
                     "max_speed", "max_acceleration"});
  if (auto s = root.member("schema", false)) {
    // 1 written as 1.0 is 1 all the same.
    if (!s->raw().is_number() || s->raw().get<double>() != 1.0) {
      s->fail("expected 1 (the only schema version), got " + shown(s->raw()));
    }
  }
  Scenario sc;
  const Node name = root.at("name");
  sc.name = name.string();
  // The name becomes a folder and file names (renders/<name>/<name>.mp4): a word, never a path.
  const bool word = std::all_of(sc.name.begin(), sc.name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.';
  });
  if (!word || sc.name.find_first_not_of('.') == std::string::npos || sc.name.size() > 100) {
    name.fail(
        "expected a word of at most 100 ASCII letters, digits, '-', '_' and '.' (not only "
        "dots): it names the output folder and files; got " +
        shown(name.raw()));
  }
  if (auto d = root.member("description", false)) sc.description = d->string(false);
  sc.duration = root.at("duration").positive();
  const Node step = root.at("step");
  sc.step = step.positive();
  if (sc.step > sc.duration) {
    step.fail("expected a step no larger than the duration (" + shown(doc["duration"]) + "), got " +
              shown(step.raw()));
  }
  sc.alpha = root.at("alpha").nonNegative();
  sc.beta = root.at("beta").nonNegative();
  const auto objects = root.at("objects").array(true);
  for (size_t i = 0; i < objects.size(); ++i) {
    sc.objects.push_back(readObject(objects[i], static_cast<int>(i), base));
  }
  if (auto obs = root.member("obstacles", false)) {
    for (const Node& o : obs->array(false)) {
      if (!o.raw().is_object() || !o.raw().contains("mesh")) {
        o.expectObject({"name", "center", "radius"});
        sc.obstacles.push_back(ObstacleSpec::sphere(o.at("name").name(), o.at("center").vector3(),
                                                    o.at("radius").positive()));
        continue;
      }
      o.expectObject({"name", "mesh", "position", "rotation", "scale", "cover_radius"});
      ObstacleSpec ob;
      ob.name = o.at("name").name();
      const Node meshNode = o.at("mesh");
      ob.meshFile = meshNode.string();
      if (auto p = o.member("position", false)) ob.position = p->vector3();
      if (auto r = o.member("rotation", false)) ob.rotation = r->vector3();
      if (auto sc3 = o.member("scale", false)) {
        if (sc3->raw().is_number()) {
          ob.scale = Eigen::Vector3d::Constant(sc3->positive());
        } else {
          ob.scale = sc3->vector3();
          for (int a = 0; a < 3; ++a) {
            if (!(ob.scale(a) > 0))
              sc3->element(a).fail("expected a positive number, got " + shown(sc3->raw()[a]));
          }
        }
      }
      if (auto c = o.member("cover_radius", false)) ob.coverRadius = c->positive();
      try {
        ob.mesh = loadMesh(base / ob.meshFile).transformed(ob.position, ob.rotation, ob.scale);
      } catch (const MeshError& e) {
        meshNode.fail(ob.meshFile + ": " + e.what());
      }
      sc.obstacles.push_back(std::move(ob));
    }
  }
  if (auto pairs = root.member("pairs", false)) {
    for (const Node& p : pairs->array(false)) {
      p.expectObject({"object", "avoid", "alpha", "beta"});
      PairOverride po;
      po.object = p.at("object").string();
      po.avoid = p.at("avoid").string();
      const auto a = p.member("alpha", false), b = p.member("beta", false);
      if (a.has_value() == b.has_value()) p.fail("expected exactly one of \"alpha\" or \"beta\"");
      po.parameter = a ? PairOverride::Parameter::Alpha : PairOverride::Parameter::Beta;
      po.value = a ? a->nonNegative() : b->nonNegative();
      sc.pairs.push_back(po);
    }
  }
  if (auto views = root.member("views", false)) {
    for (const Node& v : views->array(false)) {
      v.expectObject({"name", "eye", "look_at", "fov"});
      ViewSpec spec{v.at("name").name(), v.at("eye").vector3(), v.at("look_at").vector3(), 40.0};
      if (auto fov = v.member("fov", false)) {
        spec.fov = fov->positive();
        if (spec.fov >= 180.0)
          fov->fail("expected a field of view below 180 degrees, got " + shown(fov->raw()));
      }
      if ((spec.eye - spec.lookAt).norm() == 0.0)
        v.at("look_at").fail("expected a point other than the eye");
      sc.views.push_back(spec);
    }
  }
  if (auto c = root.member("controller", false)) {
    sc.controller = c->choice<ControllerKind>(
        {{"gradient", ControllerKind::Gradient}, {"paper", ControllerKind::Paper}});
  }
  if (auto a = root.member("avoidance", false)) {
    sc.avoidance = a->choice<AvoidanceKind>(
        {{"point", AvoidanceKind::Point}, {"solid", AvoidanceKind::Solid}});
  }
  if (auto t = root.member("targets_avoided", false)) {
    if (!t->raw().is_boolean()) {
      t->fail("expected true (the other objects' targets are avoided, the paper) or false, got " +
              shown(t->raw()));
    }
    sc.targetsAvoided = t->raw().get<bool>();
  }
  if (auto r = root.member("interaction_range", false)) sc.interactionRange = r->positive();
  if (auto g = root.member("gyroscopic", false)) sc.gyroscopic = g->nonNegative();
  if (auto v = root.member("max_speed", false)) sc.maxSpeed = v->positive();
  if (auto a = root.member("max_acceleration", false)) sc.maxAcceleration = a->positive();
  if (auto i = root.member("integrator", false)) {
    sc.integrator = i->choice<IntegratorKind>(
        {{"rk4", IntegratorKind::Rk4}, {"adaptive", IntegratorKind::Adaptive}});
  }
  checkScenarioRanges(sc, label);
  return sc;
}

Scenario loadScenario(const std::filesystem::path& file) {
  const std::string label = file.string();
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) {
    throw ScenarioError(file.string(), "", "is a folder, expected a scenario file (.json)");
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ScenarioError(file.string(), "", "cannot be opened (does it exist?)");
  std::ostringstream text;
  text << in.rdbuf();
  return parseScenario(text.str(), label, file.parent_path());
}

std::string scenarioToJson(const Scenario& sc) {
  auto vec = [](const Eigen::Vector3d& v) { return json::array({v(0), v(1), v(2)}); };
  json doc = {{"schema", 1},
              {"name", sc.name},
              {"duration", sc.duration},
              {"step", sc.step},
              {"alpha", sc.alpha},
              {"beta", sc.beta},
              {"controller", toString(sc.controller)},
              {"avoidance", toString(sc.avoidance)}};
  if (!sc.targetsAvoided) doc["targets_avoided"] = false;
  if (sc.interactionRange > 0.0) doc["interaction_range"] = sc.interactionRange;
  if (sc.integrator != IntegratorKind::Rk4) doc["integrator"] = toString(sc.integrator);
  if (sc.gyroscopic > 0.0) doc["gyroscopic"] = sc.gyroscopic;
  if (sc.maxSpeed > 0.0) doc["max_speed"] = sc.maxSpeed;
  if (sc.maxAcceleration > 0.0) doc["max_acceleration"] = sc.maxAcceleration;
  if (!sc.description.empty()) doc["description"] = sc.description;
  for (const ObjectSpec& o : sc.objects) {
    json object = {
        {"name", o.name},
        {"position", vec(o.position)},
        {"velocity", vec(o.velocity)},
        {"radius", o.radius},
        {"mass", o.mass},
        {"target",
         {{"name", o.target.name}, {"center", vec(o.target.center)}, {"radius", o.target.radius}}},
        {"convergence", vec(o.convergence)}};
    if (!o.modelFile.empty()) object["model"] = o.modelFile;
    if (o.maxSpeed > 0.0) object["max_speed"] = o.maxSpeed;
    if (o.maxAcceleration > 0.0) object["max_acceleration"] = o.maxAcceleration;
    doc["objects"].push_back(std::move(object));
  }
  for (const ObstacleSpec& o : sc.obstacles) {
    if (o.isMesh()) {
      doc["obstacles"].push_back({{"name", o.name},
                                  {"mesh", o.meshFile},
                                  {"position", vec(o.position)},
                                  {"rotation", vec(o.rotation)},
                                  {"scale", vec(o.scale)},
                                  {"cover_radius", o.coverRadius}});
    } else {
      doc["obstacles"].push_back(
          {{"name", o.name}, {"center", vec(o.center)}, {"radius", o.radius}});
    }
  }
  for (const PairOverride& p : sc.pairs) {
    const char* key = p.parameter == PairOverride::Parameter::Alpha ? "alpha" : "beta";
    doc["pairs"].push_back({{"object", p.object}, {"avoid", p.avoid}, {key, p.value}});
  }
  for (const ViewSpec& v : sc.views) {
    doc["views"].push_back(
        {{"name", v.name}, {"eye", vec(v.eye)}, {"look_at", vec(v.lookAt)}, {"fov", v.fov}});
  }
  return doc.dump(2) + "\n";
}

}  // namespace findpath
