#pragma once
// The one JSON field reader: it walks one JSON object, takes the keys it
// knows (checking type and range) and, at finish(), refuses any it did not
// take. Every refusal is one line, "PATH: WHAT (got VALUE)", thrown as the
// caller's error type: JobError for job specs (common/job_json.h),
// MessageError for protocol messages (common/messages.h).

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace rheo {

// A range of real numbers, each end open or closed; an infinite end is no bound.
struct Interval {
  double lo = -std::numeric_limits<double>::infinity();
  bool lo_open = false;
  double hi = std::numeric_limits<double>::infinity();
  bool hi_open = false;

  static Interval at_least(double lo) { return {lo, false}; }
  static Interval above(double lo) { return {lo, true}; }

  bool contains(double x) const {
    return std::isfinite(x) && (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
  }
  // " in (0, 1]", " >= 0", " < 5", or "" without bounds.
  std::string text() const {
    const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
    if (has_lo && has_hi)
      return std::string(" in ") + (lo_open ? "(" : "[") + number(lo) + ", " + number(hi) + (hi_open ? ")" : "]");
    if (has_lo) return std::string(lo_open ? " > " : " >= ") + number(lo);
    if (has_hi) return std::string(hi_open ? " < " : " <= ") + number(hi);
    return "";
  }
  static std::string number(double x) {
    std::ostringstream os;
    os << x;
    return os.str();
  }
};

template <class Error>
class JsonFields {
 public:
  using json = nlohmann::json;
  static constexpr std::size_t kAnyLength = std::numeric_limits<std::size_t>::max();

  // list_allowed: the reason for an unknown key lists the keys this reader took.
  JsonFields(const json& obj, std::string path, bool list_allowed = false)
      : obj_(obj), path_(std::move(path)), list_allowed_(list_allowed) {
    if (!obj_.is_object()) fail(path_, "must be an object", obj_);
  }

  [[noreturn]] static void fail(const std::string& path, const std::string& what, const json& got) {
    std::string g = got.dump();
    if (g.size() > 60) g = g.substr(0, 57) + "...";
    throw Error(path + ": " + what + " (got " + g + ")");
  }

  // The value of `key`, or nullptr when it is absent (absent and required: refused).
  const json* take(const char* key, bool required = false) {
    known_.push_back(key);
    taken_.insert(key);
    auto it = obj_.find(key);
    if (it == obj_.end()) {
      if (required) throw Error(sub(key) + ": required");
      return nullptr;
    }
    return &*it;
  }

  // A number in `range`; `dflt` when absent.
  double real(const char* key, bool required, const Interval& range, double dflt = 0.0) {
    const json* v = take(key, required);
    if (!v) return dflt;
    if (!v->is_number()) fail(sub(key), "must be a number" + range.text(), *v);
    const double x = v->get<double>();
    if (!range.contains(x)) fail(sub(key), "must be" + range.text(), *v);
    return x;
  }
  // A number >= lo.
  double real(const char* key, bool required, double lo, double dflt = 0.0) {
    return real(key, required, Interval::at_least(lo), dflt);
  }

  // The string "auto" (nullopt) or a number in `range`; `dflt` when absent.
  std::optional<double> real_or_auto(const char* key, const Interval& range, std::optional<double> dflt) {
    const json* v = take(key, false);
    if (!v) return dflt;
    if (v->is_string() && v->get<std::string>() == "auto") return std::nullopt;
    const std::string what = "must be \"auto\" or a number" + range.text();
    if (!v->is_number() || !range.contains(v->get<double>())) fail(sub(key), what, *v);
    return v->get<double>();
  }

  // An integer in [lo, hi]; `dflt` when absent.
  std::int64_t integer(const char* key, bool required, std::int64_t lo, std::int64_t hi, std::int64_t dflt = 0) {
    const json* v = take(key, required);
    if (!v) return dflt;
    const std::string what = "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    if (!v->is_number_integer()) fail(sub(key), what, *v);
    if (v->is_number_unsigned() && (hi < 0 || v->get<std::uint64_t>() > static_cast<std::uint64_t>(hi)))
      fail(sub(key), what, *v);
    const auto x = v->get<std::int64_t>();
    if (x < lo || x > hi) fail(sub(key), what, *v);
    return x;
  }

  bool boolean(const char* key, bool dflt) {
    const json* v = take(key, false);
    if (!v) return dflt;
    if (!v->is_boolean()) fail(sub(key), "must be true or false", *v);
    return v->get<bool>();
  }

  // A string of at most max_chars bytes; "" when absent.
  std::string text(const char* key, bool required, std::size_t max_chars = kAnyLength, bool nonempty = false) {
    const json* v = take(key, required);
    if (!v) return {};
    if (!v->is_string()) fail(sub(key), "must be a string", *v);
    auto s = v->get<std::string>();
    if (s.size() > max_chars) fail(sub(key), "must be at most " + std::to_string(max_chars) + " characters", *v);
    if (nonempty && s.empty()) fail(sub(key), "must not be empty", *v);
    return s;
  }

  // A string of printable ASCII only (0x20..0x7e): what ends up in log
  // lines and the store's worker column cannot carry newlines or escapes.
  std::string printable(const char* key, bool required, std::size_t max_chars, bool nonempty = false) {
    std::string s = text(key, required, max_chars, nonempty);
    for (const unsigned char c : s)
      if (c < 0x20 || c > 0x7e) fail(sub(key), "must be printable ASCII (0x20 to 0x7e)", obj_.at(key));
    return s;
  }

  std::string sub(const std::string& key) const { return path_ + "." + key; }

  void finish() const {
    for (auto it = obj_.begin(); it != obj_.end(); ++it)
      if (!taken_.count(it.key())) fail(sub(it.key()), list_allowed_ ? "unknown key; allowed: " + allowed() : "unknown key", it.value());
  }

 private:
  std::string allowed() const {
    std::string s;
    for (const auto& k : known_) s += (s.empty() ? "" : ", ") + k;
    return s;
  }

  const json& obj_;
  std::string path_;
  bool list_allowed_ = false;
  std::vector<std::string> known_;
  std::set<std::string> taken_;
};

}  // namespace rheo
