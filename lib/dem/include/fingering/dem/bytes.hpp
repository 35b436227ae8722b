#pragma once
// The byte stream the engine saves itself into (Engine::save / restore) and the run's
// checkpoint is made of: little-endian native PODs, each vector as u64 length + raw elements,
// each string as u64 length + bytes. A reader that runs out, or a length larger than what is
// left, is InputError "<where>: checkpoint is truncated".
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "fingering/core/error.hpp"

namespace fingering::dem {

struct ByteWriter {
  std::string buf;
  template <class T>
  void pod(const T& v) {
    buf.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    pod(static_cast<std::uint64_t>(v.size()));
    if (!v.empty()) buf.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void str(const std::string& s) {
    pod(static_cast<std::uint64_t>(s.size()));
    buf.append(s);
  }
};

struct ByteReader {
  const std::string& buf;
  std::size_t pos = 0;
  std::string where;  ///< the file, for messages
  void need(std::size_t n) const {
    if (buf.size() - pos < n) throw InputError(where + ": checkpoint is truncated");
  }
  template <class T>
  T pod() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, buf.data() + pos, sizeof v);
    pos += sizeof v;
    return v;
  }
  template <class T>
  void vec(std::vector<T>& v) {
    const auto n = pod<std::uint64_t>();
    if (n > (buf.size() - pos) / sizeof(T)) throw InputError(where + ": checkpoint is truncated");
    v.resize(n);
    if (n > 0) std::memcpy(v.data(), buf.data() + pos, n * sizeof(T));
    pos += n * sizeof(T);
  }
  std::string str() {
    const auto n = pod<std::uint64_t>();
    need(n);
    std::string s = buf.substr(pos, n);
    pos += n;
    return s;
  }
  bool at_end() const { return pos == buf.size(); }
};

}  // namespace fingering::dem
