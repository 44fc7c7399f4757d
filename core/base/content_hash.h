// A 64-bit FNV-style hash of values fed one after another: what a cache keys its entries by when
// they are made from plain data (render/lights/world_map.h: the world's program, images, camera).
// The same in every process and build; not for security.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>

namespace morpho {

class ContentHash {
 public:
  // Eight bytes at a time (pixel arrays of hundreds of MiB), each step a bijection of the state:
  // xor, FNV's multiply, a rotation that carries the high bits down; the rest byte by byte.
  ContentHash& bytes(const void* data, size_t count) {
    const auto* p = static_cast<const unsigned char*>(data);
    size_t i = 0;
    for (; i + 8 <= count; i += 8) {
      uint64_t word;
      std::memcpy(&word, p + i, 8);
      value_ = (value_ ^ word) * kPrime;
      value_ = (value_ << 31) | (value_ >> 33);
    }
    for (; i < count; ++i) value_ = (value_ ^ p[i]) * kPrime;
    return *this;
  }
  // Arithmetic values and arrays of them by their bytes, strings by theirs and their length.
  template <class T>
  ContentHash& add(const T& v) {
    static_assert(std::is_arithmetic_v<T> || std::is_enum_v<T>);
    return bytes(&v, sizeof v);
  }
  template <class T>
  ContentHash& add(std::span<const T> values) {
    static_assert(std::is_arithmetic_v<T>);
    add(values.size());
    return bytes(values.data(), values.size_bytes());
  }
  ContentHash& add(const std::string& s) { return add(std::string_view(s)); }
  ContentHash& add(std::string_view s) {
    add(s.size());
    return bytes(s.data(), s.size());
  }
  uint64_t value() const { return value_; }

 private:
  static constexpr uint64_t kPrime = 1099511628211ull;
  uint64_t value_ = 1469598103934665603ull;
};

}  // namespace morpho
