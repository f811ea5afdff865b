#pragma once
// Little binary writer/reader for checkpoint blobs: trivially-copyable values
// and vectors of them, appended in order, with a trailing FNV-1a 64 checksum.
// Blobs are read on the same machine kind that wrote them (README.md
// "Promises": bit-identical resume holds for the same binary and machine
// kind), so the byte order is the host's.

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "common/blob.h"

namespace rheo {

inline std::uint64_t fnv1a64(const std::uint8_t* data, std::size_t n) {
  std::uint64_t h = 1469598103934665603ull;
  for (std::size_t k = 0; k < n; ++k) {
    h ^= data[k];
    h *= 1099511628211ull;
  }
  return h;
}

class BlobWriter {
 public:
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
    bytes_.insert(bytes_.end(), p, p + sizeof(T));
  }
  template <class T>
  void put_vector(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    put<std::uint64_t>(v.size());
    const auto* p = reinterpret_cast<const std::uint8_t*>(v.data());
    bytes_.insert(bytes_.end(), p, p + v.size() * sizeof(T));
  }
  void put_string(const std::string& s) {
    put<std::uint64_t>(s.size());
    bytes_.insert(bytes_.end(), s.begin(), s.end());
  }
  // Appends the checksum of everything so far and hands the bytes over.
  Blob finish() {
    const std::uint64_t h = fnv1a64(bytes_.data(), bytes_.size());
    put(h);
    return std::move(bytes_);
  }

 private:
  Blob bytes_;
};

class BlobReader {
 public:
  // Verifies the trailing checksum; throws std::runtime_error if it fails.
  explicit BlobReader(const Blob& blob) : data_(blob) {
    if (data_.size() < sizeof(std::uint64_t)) throw std::runtime_error("checkpoint: truncated blob");
    end_ = data_.size() - sizeof(std::uint64_t);
    std::uint64_t stored;
    std::memcpy(&stored, data_.data() + end_, sizeof stored);
    if (stored != fnv1a64(data_.data(), end_)) throw std::runtime_error("checkpoint: checksum mismatch");
  }
  template <class T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    need(sizeof(T));
    T v;
    std::memcpy(&v, data_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  template <class T>
  std::vector<T> get_vector() {
    const auto n = get<std::uint64_t>();
    if (n > (end_ - pos_) / sizeof(T)) throw std::runtime_error("checkpoint: vector length past end");
    std::vector<T> v(n);
    std::memcpy(v.data(), data_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
    return v;
  }
  std::string get_string() {
    const auto n = get<std::uint64_t>();
    need(n);
    std::string s(reinterpret_cast<const char*>(data_.data() + pos_), n);
    pos_ += n;
    return s;
  }
  bool at_end() const { return pos_ == end_; }

 private:
  void need(std::size_t n) const {
    if (n > end_ - pos_) throw std::runtime_error("checkpoint: truncated blob");
  }
  const Blob& data_;
  std::size_t pos_ = 0, end_ = 0;
};

}  // namespace rheo
