#include "pipeline/config/binder.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/utf8.h"

namespace mg::config {

Binder Binder::loader(const YAML::Node& node, std::string path) {
  if (node && !node.IsNull() && !node.IsMap())
    throw bad_input("expected a mapping of keys").field(path.empty() ? "<root>" : path);
  return Binder(Mode::Load, node, nullptr, std::move(path));
}

Binder Binder::dumper(YAML::Emitter& out, std::string path) {
  return Binder(Mode::Dump, YAML::Node(), &out, std::move(path));
}

void Binder::section(const std::string& key, const std::function<void(Binder&)>& bind) {
  known_.push_back(key);
  const std::string path = path_of(key);
  if (mode_ == Mode::Load) {
    YAML::Node child = (node_ && node_.IsMap() && node_[key]) ? node_[key] : YAML::Node();
    Binder sub = loader(child, path);
    bind(sub);
    sub.finish();
  } else {
    *out_ << YAML::Key << key << YAML::Value << YAML::BeginMap;
    Binder sub = dumper(*out_, path);
    bind(sub);
    *out_ << YAML::EndMap;
  }
}

void Binder::finish() {
  if (mode_ != Mode::Load || !node_ || !node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string key = kv.first.as<std::string>();
    if (std::find(known_.begin(), known_.end(), key) != known_.end()) continue;
    Error e = bad_input("unknown key");
    e.field(path_of(key));
    std::string near = closest(key, known_);
    if (!near.empty()) e.hint("did you mean '" + path_of(near) + "'?");
    else {
      std::string all;
      for (const auto& k : known_) all += (all.empty() ? "" : ", ") + k;
      e.hint("valid keys here: " + all);
    }
    throw e;
  }
}

std::string closest(const std::string& word, const std::vector<std::string>& candidates) {
  auto distance = [](const std::string& a, const std::string& b) {
    std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
    for (size_t i = 1; i <= a.size(); ++i) {
      cur[0] = i;
      for (size_t j = 1; j <= b.size(); ++j)
        cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
      std::swap(prev, cur);
    }
    return prev[b.size()];
  };
  std::string best;
  size_t best_d = std::max<size_t>(2, word.size() / 2) + 1;
  for (const auto& c : candidates) {
    size_t d = distance(word, c);
    if (d < best_d) { best_d = d; best = c; }
  }
  return best;
}

void apply_override(YAML::Node& root, const std::string& assignment) {
  auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw bad_input("--set expects key.path=value, got '" + assignment + "'");
  const std::string path = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  if (first_invalid_utf8(assignment) != std::string::npos)
    throw bad_input("--set " + path + ": the value is not UTF-8");
  YAML::Node value;
  try {
    value = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw bad_input("--set " + path + ": cannot parse value '" + text + "': " + e.msg);
  }
  if (!value) value = YAML::Node(std::string());
  std::vector<std::string> parts;
  std::stringstream ss(path);
  for (std::string p; std::getline(ss, p, '.');) {
    if (p.empty()) throw bad_input("--set: empty component in key path '" + path + "'");
    parts.push_back(p);
  }
  if (!root || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  // yaml-cpp nodes are handles: walk with reset() so assignment never aliases nodes.
  std::vector<YAML::Node> chain{root};
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node cur = chain.back();
    if (!cur.IsMap()) throw bad_input("--set " + path + ": '" + parts[i] + "' is not a section");
    YAML::Node next = cur[parts[i]];
    if (!next || next.IsNull()) { cur[parts[i]] = YAML::Node(YAML::NodeType::Map); next = cur[parts[i]]; }
    chain.push_back(next);
  }
  YAML::Node last = chain.back();
  if (!last.IsMap()) throw bad_input("--set " + path + ": parent is not a section");
  last[parts.back()] = value;
}

namespace detail {

bool read_scalar(const YAML::Node& n, bool& out) {
  if (!n.IsScalar()) return false;
  const std::string& s = n.Scalar();
  if (s == "true" || s == "True" || s == "TRUE") { out = true; return true; }
  if (s == "false" || s == "False" || s == "FALSE") { out = false; return true; }
  return false;
}

bool read_scalar(const YAML::Node& n, int64_t& out) {
  if (!n.IsScalar() || n.Tag() == "!") return false;  // quoted strings are not numbers
  const std::string& s = n.Scalar();
  if (s.empty()) return false;
  size_t pos = 0;
  try {
    long long v = std::stoll(s, &pos, 10);
    if (pos != s.size()) return false;
    out = v;
    return true;
  } catch (...) {
    return false;
  }
}

bool read_scalar(const YAML::Node& n, int& out) {
  int64_t v;
  if (!read_scalar(n, v) || v < INT32_MIN || v > INT32_MAX) return false;
  out = int(v);
  return true;
}

bool read_scalar(const YAML::Node& n, double& out) {
  if (!n.IsScalar() || n.Tag() == "!") return false;
  const std::string& s = n.Scalar();
  if (s.empty()) return false;
  size_t pos = 0;
  try {
    double v = std::stod(s, &pos);
    if (pos != s.size() || !std::isfinite(v)) return false;
    out = v;
    return true;
  } catch (...) {
    return false;
  }
}

bool read_scalar(const YAML::Node& n, std::string& out) {
  if (!n.IsScalar()) return false;
  out = n.Scalar();
  return true;
}

void emit(YAML::Emitter& out, const bool& v) { out << (v ? "true" : "false"); }
void emit(YAML::Emitter& out, const int& v) { out << v; }
void emit(YAML::Emitter& out, const int64_t& v) { out << static_cast<long long>(v); }
void emit(YAML::Emitter& out, const double& v) {
  // Shortest text that reads back as the same double (0.1 stays "0.1").
  std::string s;
  for (int prec = 6; prec <= 17; ++prec) {
    std::ostringstream ss;
    ss.precision(prec);
    ss << v;
    s = ss.str();
    if (std::stod(s) == v) break;
  }
  // Keep doubles recognisable as numbers with a fraction or exponent.
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  out << s;
}
void emit(YAML::Emitter& out, const std::string& v) {
  out << YAML::DoubleQuoted << v;
}

}  // namespace detail
}  // namespace mg::config
