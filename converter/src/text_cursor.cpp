#include "text_cursor.h"

#include <charconv>
#include <cstdlib>
#include <limits>

namespace pwmesh {
namespace {

// std::from_chars does not accept the leading '+' that some writers emit.
std::string_view withoutPlus(std::string_view w) {
  if (w.size() > 1 && w[0] == '+' && ((w[1] >= '0' && w[1] <= '9') || w[1] == '.')) w.remove_prefix(1);
  return w;
}

// from_chars reports overflow and underflow alike; strtod on a NUL-terminated
// copy tells them apart (it returns +-HUGE_VAL or 0). Only reached for
// numbers beyond the type's range, so the copy costs nothing in practice.
double parseOutOfRange(std::string_view w) {
  std::string copy(w);
  return std::strtod(copy.c_str(), nullptr);
}

float narrowToFloat(double d) {
  constexpr double kMax = std::numeric_limits<float>::max();
  if (d > kMax) return std::numeric_limits<float>::infinity();
  if (d < -kMax) return -std::numeric_limits<float>::infinity();
  return static_cast<float>(d);
}

template <class T>
bool parseWhole(std::string_view w, T& out) {
  const char* e = w.data() + w.size();
  auto r = std::from_chars(w.data(), e, out);
  return r.ec == std::errc() && r.ptr == e;
}

}  // namespace

bool parseFloat(std::string_view word, float& out) {
  std::string_view w = withoutPlus(word);
  const char* e = w.data() + w.size();
  auto r = std::from_chars(w.data(), e, out);
  if (r.ptr != e || w.empty()) return false;
  if (r.ec == std::errc::result_out_of_range) {
    double d = 0;
    if (!parseDouble(w, d)) return false;
    out = narrowToFloat(d);
    return true;
  }
  return r.ec == std::errc();
}

bool parseDouble(std::string_view word, double& out) {
  std::string_view w = withoutPlus(word);
  const char* e = w.data() + w.size();
  auto r = std::from_chars(w.data(), e, out);
  if (r.ptr != e || w.empty()) return false;
  if (r.ec == std::errc::result_out_of_range) {
    out = parseOutOfRange(w);
    return true;
  }
  return r.ec == std::errc();
}

bool parseInt(std::string_view word, int64_t& out) { return parseWhole(withoutPlus(word), out); }

std::string quoteWord(std::string_view word) {
  constexpr size_t kMaxShown = 24;
  std::string out = "'";
  for (size_t i = 0; i < word.size() && i < kMaxShown; ++i) {
    unsigned char c = static_cast<unsigned char>(word[i]);
    out += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
  }
  if (word.size() > kMaxShown) out += "...";
  return out + "'";
}

}  // namespace pwmesh
