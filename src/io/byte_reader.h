// Bounds-checked reading of binary data held in memory: every read checks
// the bytes left first, so a truncated or lying file ends in InputError,
// never in a read past the end.
#ifndef RANGEBREP_IO_BYTE_READER_H_
#define RANGEBREP_IO_BYTE_READER_H_

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include "rangebrep/errors.h"

namespace rangebrep::io_internal {

class ByteReader {
 public:
  // data must outlive the reader; path and what name the file and its
  // format in messages ("truncated Sun raster data").
  ByteReader(std::string_view data, const std::string& path,
             const std::string& what)
      : data_(data), path_(path), what_(what) {}

  size_t position() const { return pos_; }
  size_t remaining() const { return data_.size() - pos_; }

  void Skip(size_t n) {
    Need(n);
    pos_ += n;
  }
  // The next n bytes, without copying.
  std::string_view Take(size_t n) {
    Need(n);
    std::string_view out = data_.substr(pos_, n);
    pos_ += n;
    return out;
  }
  uint8_t U8() {
    Need(1);
    return static_cast<uint8_t>(data_[pos_++]);
  }
  uint16_t U16(bool big_endian) {
    return static_cast<uint16_t>(Unsigned(2, big_endian));
  }
  uint32_t U32(bool big_endian) {
    return static_cast<uint32_t>(Unsigned(4, big_endian));
  }
  uint64_t U64(bool big_endian) { return Unsigned(8, big_endian); }
  int32_t I32BigEndian() {
    uint32_t u = U32(true);
    int32_t out;
    std::memcpy(&out, &u, sizeof out);
    return out;
  }

  // Throws "truncated ..." unless n more bytes are there.
  void Need(size_t n) const {
    if (n > remaining()) {
      throw InputError(path_, "truncated " + what_ + " (needs " +
                                  std::to_string(n) + " more bytes at offset " +
                                  std::to_string(pos_) + ", file has " +
                                  std::to_string(remaining()) + ")");
    }
  }

 private:
  uint64_t Unsigned(int bytes, bool big_endian) {
    Need(static_cast<size_t>(bytes));
    uint64_t out = 0;
    for (int i = 0; i < bytes; ++i) {
      const uint64_t b = static_cast<uint8_t>(data_[pos_ + i]);
      out |= big_endian ? b << (8 * (bytes - 1 - i)) : b << (8 * i);
    }
    pos_ += static_cast<size_t>(bytes);
    return out;
  }

  std::string_view data_;
  size_t pos_ = 0;
  std::string path_;
  std::string what_;
};

}  // namespace rangebrep::io_internal

#endif  // RANGEBREP_IO_BYTE_READER_H_
