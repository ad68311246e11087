// A small JSON writer for the result files (grid.json, steady.json, ...).
// Values are built as a tree and printed with full double precision;
// non-finite numbers are written as null (JSON has no NaN) and the caller
// is expected to have refused them before.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace sdeu {

class Json {
public:
  enum class Kind { Null, Bool, Number, String, Array, Object };

  Json() = default;
  Json(std::nullptr_t) {}
  Json(bool b) : kind_(Kind::Bool), bool_(b) {}
  Json(double x) : kind_(Kind::Number), number_(x) {}
  Json(int x) : kind_(Kind::Number), number_(x), integer_(true) {}
  Json(long x) : kind_(Kind::Number), number_(double(x)), integer_(true) {}
  Json(unsigned long x) : kind_(Kind::Number), number_(double(x)), integer_(true) {}
  Json(const char *s) : kind_(Kind::String), string_(s) {}
  Json(std::string s) : kind_(Kind::String), string_(std::move(s)) {}

  static Json array() { Json j; j.kind_ = Kind::Array; return j; }
  static Json object() { Json j; j.kind_ = Kind::Object; return j; }
  static Json pair(double a, double b) { Json j = array(); j.push(a); j.push(b); return j; }

  Json &push(Json v) { kind_ = Kind::Array; items_.push_back(std::move(v)); return *this; }
  Json &operator[](const std::string &key); // object member, kept in insertion order

  std::string dump(int indent = 2) const;

private:
  void write(std::string &out, int indent, int level) const;
  Kind kind_ = Kind::Null;
  bool bool_ = false;
  double number_ = 0.0;
  bool integer_ = false;
  std::string string_;
  std::vector<Json> items_;
  std::vector<std::pair<std::string, Json>> members_;
};

// Writes `text` to `path` atomically: to a temporary file in the same
// directory, flushed, then renamed over the target, so a reader never sees
// a truncated file and an earlier good file survives a failed run. Throws
// naming the path on failure.
void write_file_atomically(const std::string &path, const std::string &text);

// Creates the directory (and its parents); throws naming it if that fails or
// if it is not writable.
void make_output_directory(const std::string &dir);

} // namespace sdeu
