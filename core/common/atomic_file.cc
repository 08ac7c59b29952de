#include "core/common/atomic_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>

#include "core/common/error.h"

namespace aerosens {

AtomicFile::AtomicFile(std::filesystem::path path) : path_(std::move(path)) {
  tmp_path_ = path_;
  tmp_path_ += ".tmp." + std::to_string(::getpid());
  errno = 0;
  out_.open(tmp_path_, std::ios::out | std::ios::trunc | std::ios::binary);
  if (!out_) {
    const int err = errno;
    throw JobError("cannot write '" + path_.string() + "': " +
                   (err != 0 ? std::string(std::strerror(err))
                             : std::string("the directory does not exist or is not writable")) +
                   " (nothing was written there)");
  }
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::error_code ec;
    std::filesystem::remove(tmp_path_, ec);
  }
}

void AtomicFile::Commit() {
  out_.flush();
  const bool ok = static_cast<bool>(out_);
  out_.close();
  if (!ok || out_.fail()) {
    std::error_code ec;
    std::filesystem::remove(tmp_path_, ec);
    committed_ = true;
    throw JobError("writing '" + path_.string() +
                   "' failed (disk full or I/O error); that file was left as it was (the partial "
                   "copy was removed)");
  }
  std::error_code ec;
  std::filesystem::rename(tmp_path_, path_, ec);
  if (ec) {
    std::filesystem::remove(tmp_path_, ec);
    committed_ = true;
    throw JobError("cannot rename temporary file onto '" + path_.string() + "': " + ec.message() +
                   "; that file was left as it was (the temporary copy was removed)");
  }
  committed_ = true;
}

void WriteFileAtomically(const std::filesystem::path& path, const std::string& content) {
  AtomicFile file(path);
  file.stream() << content;
  file.Commit();
}

}  // namespace aerosens
