#pragma once
// Strict YAML -> typed structs. A section is bound by a function that lists its fields:
//
//   void bind(Binder& b, VqvaeOptions& o) {
//     b.field("width", o.width).min(1);
//     b.field("quantizer", o.quantizer).one_of({"ema_reset"});
//     b.section("train", [&](Binder& t) { bind(t, o.train); });
//   }
//
// The same function serves two modes: Load (read and validate a YAML node; keys absent
// from the YAML keep the struct's defaults) and Dump (emit the resolved values, for
// `config show` and for the resolved config written next to every output). In Load
// mode, a key that no field names is an error that names the key path and the closest
// valid key; a wrong type or an out-of-range value names the key path too (exit 2).
#include <yaml-cpp/yaml.h>

#include <functional>
#include <initializer_list>
#include <set>
#include <string>
#include <vector>

#include "core/error.h"

namespace mg::config {

class Binder;

// Returned by Binder::field so range checks read naturally; each check runs at once
// (Load mode only) and throws mg::Error naming the key path.
template <class T>
class FieldCheck {
 public:
  FieldCheck(Binder& b, std::string path, T& value) : b_(b), path_(std::move(path)), v_(value) {}
  FieldCheck& min(const T& lo);
  FieldCheck& max(const T& hi);
  FieldCheck& greater_than(const T& lo);
  FieldCheck& one_of(std::initializer_list<T> allowed);

 private:
  Binder& b_;
  std::string path_;
  T& v_;
};

class Binder {
 public:
  enum class Mode { Load, Dump };

  // Load mode: `node` is the mapping for this level (a null node means "all defaults").
  static Binder loader(const YAML::Node& node, std::string path = "");
  // Dump mode: emits into `out` (a YAML::Emitter inside a map).
  static Binder dumper(YAML::Emitter& out, std::string path = "");

  bool loading() const { return mode_ == Mode::Load; }

  // Supported T: bool, int, int64_t, double, std::string, std::vector<std::string>,
  // std::vector<int>, std::vector<double>. `help` is a one-line comment shown by dumps.
  template <class T>
  FieldCheck<T> field(const std::string& key, T& value);

  void section(const std::string& key, const std::function<void(Binder&)>& bind);

  // Load mode: throws if the node has keys that no field/section named. Called by
  // section() and by the top-level loader after binding.
  void finish();

  std::string path_of(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

 private:
  Binder(Mode mode, YAML::Node node, YAML::Emitter* out, std::string path)
      : mode_(mode), node_(std::move(node)), out_(out), path_(std::move(path)) {}
  Mode mode_;
  YAML::Node node_;
  YAML::Emitter* out_;
  std::string path_;
  std::vector<std::string> known_;
};

// The closest of `candidates` to `word` by edit distance (empty if none is close).
std::string closest(const std::string& word, const std::vector<std::string>& candidates);

// Applies `--set a.b.c=value` to a YAML tree (value parsed as YAML, so numbers, bools
// and [lists] work). Throws mg::Error (exit 2) on a malformed assignment.
void apply_override(YAML::Node& root, const std::string& assignment);

// ---- template implementation -------------------------------------------------------

namespace detail {
template <class T> struct TypeName;
template <> struct TypeName<bool> { static const char* get() { return "a boolean"; } };
template <> struct TypeName<int> { static const char* get() { return "an integer"; } };
template <> struct TypeName<int64_t> { static const char* get() { return "an integer"; } };
template <> struct TypeName<double> { static const char* get() { return "a number"; } };
template <> struct TypeName<std::string> { static const char* get() { return "a string"; } };
template <> struct TypeName<std::vector<std::string>> { static const char* get() { return "a list of strings"; } };
template <> struct TypeName<std::vector<int>> { static const char* get() { return "a list of integers"; } };
template <> struct TypeName<std::vector<double>> { static const char* get() { return "a list of numbers"; } };

// Reads a scalar strictly: "3.5" is not an int, "yes" is not a string-typed bool, etc.
bool read_scalar(const YAML::Node& n, bool& out);
bool read_scalar(const YAML::Node& n, int& out);
bool read_scalar(const YAML::Node& n, int64_t& out);
bool read_scalar(const YAML::Node& n, double& out);
bool read_scalar(const YAML::Node& n, std::string& out);
template <class E>
bool read_scalar(const YAML::Node& n, std::vector<E>& out) {
  if (!n.IsSequence()) return false;
  std::vector<E> v;
  for (const auto& item : n) {
    E e;
    if (!item.IsScalar() || !read_scalar(item, e)) return false;
    v.push_back(e);
  }
  out = std::move(v);
  return true;
}
void emit(YAML::Emitter& out, const bool& v);
void emit(YAML::Emitter& out, const int& v);
void emit(YAML::Emitter& out, const int64_t& v);
void emit(YAML::Emitter& out, const double& v);
void emit(YAML::Emitter& out, const std::string& v);
template <class E>
void emit(YAML::Emitter& out, const std::vector<E>& v) {
  out << YAML::Flow << YAML::BeginSeq;
  for (const auto& e : v) emit(out, e);
  out << YAML::EndSeq;
}
template <class T> std::string show(const T& v) {
  YAML::Emitter e;
  emit(e, v);
  return e.c_str();
}
}  // namespace detail

template <class T>
FieldCheck<T> Binder::field(const std::string& key, T& value) {
  known_.push_back(key);
  const std::string path = path_of(key);
  if (mode_ == Mode::Load) {
    if (node_ && node_.IsMap() && node_[key]) {
      YAML::Node n = node_[key];
      if (n.IsNull() || !detail::read_scalar(n, value))
        throw bad_input("expected " + std::string(detail::TypeName<T>::get()))
            .field(path);
    }
  } else {
    *out_ << YAML::Key << key << YAML::Value;
    detail::emit(*out_, value);
  }
  return FieldCheck<T>(*this, path, value);
}

template <class T>
FieldCheck<T>& FieldCheck<T>::min(const T& lo) {
  if (b_.loading() && v_ < lo)
    throw bad_input("value " + detail::show(v_) + " is below the minimum " + detail::show(lo)).field(path_);
  return *this;
}
template <class T>
FieldCheck<T>& FieldCheck<T>::max(const T& hi) {
  if (b_.loading() && hi < v_)
    throw bad_input("value " + detail::show(v_) + " is above the maximum " + detail::show(hi)).field(path_);
  return *this;
}
template <class T>
FieldCheck<T>& FieldCheck<T>::greater_than(const T& lo) {
  if (b_.loading() && !(lo < v_))
    throw bad_input("value " + detail::show(v_) + " must be greater than " + detail::show(lo)).field(path_);
  return *this;
}
template <class T>
FieldCheck<T>& FieldCheck<T>::one_of(std::initializer_list<T> allowed) {
  if (!b_.loading()) return *this;
  for (const auto& a : allowed)
    if (a == v_) return *this;
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + detail::show(a);
  throw bad_input("value " + detail::show(v_) + " is not one of: " + list).field(path_);
}

}  // namespace mg::config
