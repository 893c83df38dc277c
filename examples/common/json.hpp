// A minimal JSON writer for the examples' result files: fixed number formatting so the same run gives the
// same bytes. Written by hand because the examples only write, never read, a handful of values.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

namespace feeler_examples {

class Json {
 public:
  static Json number(double v, int digits = 4) {
    char b[48];
    std::snprintf(b, sizeof b, "%.*f", digits, v);
    return Json(b);
  }
  static Json integer(long long v) { return Json(std::to_string(v)); }
  static Json boolean(bool v) { return Json(v ? "true" : "false"); }
  static Json string(const std::string& s) {
    std::string out = "\"";
    for (char c : s) {
      if (c == '"' || c == '\\') {
        out += '\\';
        out += c;
      } else if (static_cast<unsigned char>(c) < 0x20) {  // control characters as \u00XX
        char u[8];
        std::snprintf(u, sizeof u, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
        out += u;
      } else {
        out += c;
      }
    }
    return Json(out + "\"");
  }
  static Json array(const std::vector<Json>& items) {
    std::string out = "[";
    for (std::size_t i = 0; i < items.size(); ++i) out += (i ? ", " : "") + items[i].text_;
    return Json(out + "]");
  }
  template <class T, class F>
  static Json array_of(const std::vector<T>& v, F&& f) {
    std::vector<Json> items;
    for (const auto& x : v) items.push_back(f(x));
    return array(items);
  }

  /// An object built field by field, in insertion order.
  class Object {
   public:
    Object& add(const std::string& key, const Json& value) {
      fields_.push_back(string(key).text_ + ": " + value.text_);
      return *this;
    }
    Json json(int indent = 0) const {
      const std::string pad(static_cast<std::size_t>(indent + 2), ' ');
      std::string out = "{";
      for (std::size_t i = 0; i < fields_.size(); ++i) out += (i ? ",\n" : "\n") + pad + fields_[i];
      return Json(out + "\n" + std::string(static_cast<std::size_t>(indent), ' ') + "}");
    }

   private:
    std::vector<std::string> fields_;
  };

  const std::string& text() const { return text_; }

 private:
  explicit Json(std::string t) : text_(std::move(t)) {}
  std::string text_;
};

}  // namespace feeler_examples
