// Whole-file reads, atomic writes and scene file names.
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>

#include "rangebrep/errors.h"
#include "rangebrep/io.h"

namespace rangebrep {
namespace {

std::string ErrnoText(int err) { return std::strerror(err); }

// A name no other writer of the same path will pick at the same time.
std::string TempName(const std::string& path) {
  static const char kDigits[] = "0123456789abcdefghijklmnopqrstuvwxyz";
  thread_local std::mt19937_64 rng(std::random_device{}() ^
                                   static_cast<uint64_t>(getpid()));
  std::string name = path + ".tmp-";
  for (int i = 0; i < 10; ++i) name += kDigits[rng() % 36];
  return name;
}

// A file name without its folder (both '/' separated).
std::string BaseName(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

std::string ReadFileBytes(const std::string& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) {
    throw InputError(path, "file not found");
  }
  if (std::filesystem::is_directory(status)) {
    throw InputError(path, "is a folder, not a file");
  }
  const int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    throw InputError(path, "cannot open file: " + ErrnoText(errno));
  }
  std::string bytes;
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = read(fd, buffer, sizeof buffer);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      close(fd);
      throw InputError(path, "cannot read file: " + ErrnoText(err));
    }
    if (n == 0) break;
    bytes.append(buffer, static_cast<size_t>(n));
  }
  close(fd);
  return bytes;
}

void WriteFileAtomic(const std::string& path, const std::string& bytes) {
  if (path.empty()) throw InputError(path, "cannot write: empty file name");
  std::string temp;
  int fd = -1;
  // O_EXCL: never clobber a file that happens to have the temporary name.
  for (int attempt = 0; attempt < 20 && fd < 0; ++attempt) {
    temp = TempName(path);
    fd = open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST) break;
  }
  if (fd < 0) {
    throw InputError(path, "cannot write: " + ErrnoText(errno));
  }
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      close(fd);
      unlink(temp.c_str());
      throw InputError(path, "cannot write: " + ErrnoText(err));
    }
    done += static_cast<size_t>(n);
  }
  if (close(fd) != 0) {
    const int err = errno;
    unlink(temp.c_str());
    throw InputError(path, "cannot write: " + ErrnoText(err));
  }
  if (std::rename(temp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    unlink(temp.c_str());
    throw InputError(path, "cannot write: " + ErrnoText(err));
  }
}

std::string ScenePrefix(const std::string& path) {
  static const char* const kSuffixes[] = {
      ".depth.png", ".depth.pgm", ".depth.tif", ".depth.tiff", ".range"};
  const std::string base = BaseName(path);
  for (const char* suffix : kSuffixes) {
    // Only a proper suffix: ".range" alone is no scene name.
    if (EndsWith(base, suffix) && base.size() > std::strlen(suffix)) {
      return path.substr(0, path.size() - std::strlen(suffix));
    }
  }
  const size_t dot = base.find_last_of('.');
  if (dot == std::string::npos || dot == 0) return path;
  return path.substr(0, path.size() - (base.size() - dot));
}

}  // namespace rangebrep
