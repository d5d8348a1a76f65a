#pragma once
// A small strict JSON value + parser + writer (RFC 8259). Used for safetensors headers,
// Hugging Face config.json, PEFT adapter configs, manifests and JSONL prompt files.
// Hostile input is expected: nesting depth is bounded, numbers are range-checked, text
// must be UTF-8, and every failure is an mg::Error (BadInput) with the byte offset.
// Output is always valid JSON that Python's json module reads back to the same values:
// numbers in their shortest round-trip form, no NaN/Infinity, UTF-8 text only.
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace mg {

class Json {
 public:
  enum class Type { Null, Bool, Number, String, Array, Object };
  using Array = std::vector<Json>;
  using Object = std::map<std::string, Json>;  // sorted keys: stable output

  Json() = default;                        // null
  Json(std::nullptr_t) {}
  Json(bool b) : type_(Type::Bool), bool_(b) {}
  Json(int v) : type_(Type::Number), num_(v), is_int_(true), int_(v) {}
  Json(int64_t v) : type_(Type::Number), num_(double(v)), is_int_(true), int_(v) {}
  Json(uint64_t v);  // past INT64_MAX: a (rounded) double
  Json(double v) : type_(Type::Number), num_(v) {}
  Json(const char* s) : type_(Type::String), str_(s) {}
  Json(std::string s) : type_(Type::String), str_(std::move(s)) {}
  Json(Array a) : type_(Type::Array), arr_(std::make_shared<Array>(std::move(a))) {}
  Json(Object o) : type_(Type::Object), obj_(std::make_shared<Object>(std::move(o))) {}
  static Json array() { return Json(Array{}); }
  static Json object() { return Json(Object{}); }
  // An array of the elements of `v` (numbers, strings, bools: anything a Json holds).
  template <typename T>
  static Json array_of(const std::vector<T>& v) {
    Array a;
    a.reserve(v.size());
    for (const auto& x : v) a.emplace_back(x);
    return Json(std::move(a));
  }
  // `v`, or null when it is NaN or infinite: for the fields whose format says that null
  // means "no value" (a metric that could not be computed). Elsewhere store the double
  // itself, and dump() refuses a non-finite one.
  static Json number_or_null(double v);

  Type type() const { return type_; }
  bool is_null() const { return type_ == Type::Null; }
  bool is_bool() const { return type_ == Type::Bool; }
  bool is_number() const { return type_ == Type::Number; }
  // True for a number written without fraction/exponent that fits int64.
  bool is_integer() const { return type_ == Type::Number && is_int_; }
  bool is_string() const { return type_ == Type::String; }
  bool is_array() const { return type_ == Type::Array; }
  bool is_object() const { return type_ == Type::Object; }

  // Typed accessors throw mg::Error (BadInput) "expected <type>" on a mismatch; `what`
  // names the field in the message (e.g. "config.json: hidden_size").
  bool as_bool(const std::string& what = "value") const;
  double as_double(const std::string& what = "value") const;
  int64_t as_int(const std::string& what = "value") const;
  const std::string& as_string(const std::string& what = "value") const;
  const Array& as_array(const std::string& what = "value") const;
  const Object& as_object(const std::string& what = "value") const;

  // Object access. contains() is false for non-objects; at() throws naming the key.
  bool contains(const std::string& key) const;
  const Json& at(const std::string& key) const;
  // Mutable access, turning a null into an object/array on first use.
  Json& operator[](const std::string& key);
  void push_back(Json v);
  size_t size() const;  // elements of an array or object, else 0

  // Compact by default; indent > 0 pretty-prints. Numbers: integers as integers, doubles
  // in the shortest form that parses back to the same double, always with a '.' or an
  // exponent ("0.05", "1.0", "1e+300"). Control characters are escaped, other text is
  // written as UTF-8. Throws mg::Error naming the key path ("steps[2].loss"): Internal
  // for a NaN or infinite number (JSON has none), BadInput for a key or string that is
  // not valid UTF-8 (text from a file or a name the user gave).
  std::string dump(int indent = 0) const;

  // Parses exactly one JSON value (surrounding whitespace allowed). `source` names the
  // input in errors. max_depth bounds nesting. Rejected: trailing characters, invalid
  // UTF-8, unpaired surrogate escapes, a key that appears twice in one object (the error
  // names it), integers past 64 bits, numbers past the double range.
  static Json parse(const std::string& text, const std::string& source = "json",
                    int max_depth = 64);

 private:
  void dump_to(std::string& out, int indent, int level, std::string& path) const;
  Type type_ = Type::Null;
  bool bool_ = false;
  double num_ = 0;
  bool is_int_ = false;
  int64_t int_ = 0;
  std::string str_;
  std::shared_ptr<Array> arr_;
  std::shared_ptr<Object> obj_;
};

}  // namespace mg
