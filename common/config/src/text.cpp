#include "uavinspect/config/text.hpp"

#include <array>
#include <charconv>

namespace uavinspect::text {

void fail(const std::string& source, const std::string& key, const std::string& value,
          const std::string& expected) {
  throw InputError(source + ": " + key + ": value '" + value + "': expected " + expected);
}

std::string fmt(double v) {
  std::array<char, 64> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), res.ptr);
}

std::string fmt_real(double v) {
  std::string s = fmt(v);
  if (s.find_first_not_of("-0123456789") == std::string::npos) s += ".0";
  return s;
}

std::string fmt(const Vec3& v) {
  return "[" + fmt(v.x()) + ", " + fmt(v.y()) + ", " + fmt(v.z()) + "]";
}

std::string fmt(const Box& b) { return "{min: " + fmt(b.lo) + ", max: " + fmt(b.hi) + "}"; }

std::string index_key(const std::string& parent, std::size_t i) {
  return parent + "[" + std::to_string(i) + "]";
}

}  // namespace uavinspect::text
