#include "stereocast/json_error.h"

#include <algorithm>
#include <nlohmann/json.hpp>
#include <vector>

namespace stereocast::detail {
namespace {

using nlohmann::json;

// A SAX pass that keeps nothing but where the text stops parsing, as a place and a field path:
// nlohmann's message for a number that overflows a double ("1e999", the only way JSON spells
// an infinity; NaN is not JSON at all) names the number but neither.
class ErrorLocator final : public nlohmann::json_sax<json> {
 public:
  std::size_t end = 0;  // just past the offending token
  std::string token;
  std::string field;  // e.g. cameras[1].O[2]

  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t, const string_t&) override { return value(); }
  bool string(string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override {
    value();
    levels_.push_back({"", kObject});
    return true;
  }
  bool key(string_t& name) override {
    levels_.back().key = name;
    return true;
  }
  bool end_object() override {
    levels_.pop_back();
    return true;
  }
  bool start_array(std::size_t) override {
    value();
    levels_.push_back({"", -1});
    return true;
  }
  bool end_array() override {
    levels_.pop_back();
    return true;
  }
  bool parse_error(std::size_t position, const std::string& last_token,
                   const nlohmann::detail::exception&) override {
    end = position;
    token = last_token;
    value();  // the value that failed takes its place in its array
    for (const Level& level : levels_)
      field += level.index == kObject ? (field.empty() ? "" : ".") + level.key
                                      : "[" + std::to_string(level.index) + "]";
    return false;
  }

 private:
  struct Level {
    std::string key;  // objects: the current key
    long index;       // arrays: the current element (-1 before the first); objects: kObject
  };
  static constexpr long kObject = -2;
  bool value() {
    if (!levels_.empty() && levels_.back().index != kObject) ++levels_.back().index;
    return true;
  }
  std::vector<Level> levels_;
};

}  // namespace

std::string json_error_message(std::string_view text, const std::exception& error) {
  const auto* e = dynamic_cast<const json::exception*>(&error);
  if (!e) return std::string("not valid JSON: ") + error.what();
  // A syntax error's message already says "at line L, column C".
  if (!dynamic_cast<const json::out_of_range*>(e))
    return std::string("not valid JSON: ") + e->what();
  ErrorLocator locator;
  (void)json::sax_parse(text, &locator);
  const std::size_t start =
      std::min(locator.end, text.size()) - std::min(locator.end, locator.token.size());
  const std::string_view before = text.substr(0, start);
  const std::size_t line_start = before.rfind('\n') + 1;  // 0 on the first line (npos + 1)
  return "line " + std::to_string(1 + std::count(before.begin(), before.end(), '\n')) +
         ", column " + std::to_string(start - line_start + 1) + ": " +
         (locator.field.empty() ? "the value" : "\"" + locator.field + "\"") + " is " +
         locator.token + ", beyond the range of a double (numbers must be finite)";
}

}  // namespace stereocast::detail
