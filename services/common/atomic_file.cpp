#include "services/common/atomic_file.hpp"

#include "services/common/error.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

namespace swarmtwin {
namespace {

namespace fs = std::filesystem;

// The message names the target, the call and the file it was made on (the temporary by its name
// alone: it is in the target's folder), and the errno text.
[[noreturn]] void Fail(const fs::path& path, const char* call, const std::string& file) {
  const int error = errno;
  throw Error(ErrorCode::kInternal, "WriteFileAtomically(" + path.string() + "): " + call + "(" + file +
                                        ") failed: " + std::strerror(error));
}

class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }
  int release() {
    const int fd = fd_;
    fd_ = -1;
    return fd;
  }

 private:
  int fd_;
};

fs::path FolderOf(const fs::path& path) { return path.has_parent_path() ? path.parent_path() : fs::path("."); }

void WriteAndSync(const fs::path& path, const fs::path& temp, std::string_view bytes) {
  const std::string name = temp.filename().string();
  Fd fd(::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644));
  if (fd.get() < 0) Fail(path, "open", name);
  std::size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd.get(), bytes.data() + written, bytes.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      Fail(path, "write", name);
    }
    written += static_cast<std::size_t>(n);
  }
  if (::fsync(fd.get()) != 0) Fail(path, "fsync", name);
  if (::close(fd.release()) != 0) Fail(path, "close", name);
}

void SyncFile(const fs::path& path, const fs::path& temp) {
  const std::string name = temp.filename().string();
  Fd fd(::open(temp.c_str(), O_RDONLY | O_CLOEXEC));
  if (fd.get() < 0) Fail(path, "open", name);
  if (::fsync(fd.get()) != 0) Fail(path, "fsync", name);
}

// Renames the synced temporary over path, then makes the rename durable.
void Publish(const fs::path& path, const fs::path& temp) {
  if (::rename(temp.c_str(), path.c_str()) != 0) Fail(path, "rename", temp.filename().string());
  const fs::path folder = FolderOf(path);
  Fd fd(::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (fd.get() < 0) Fail(path, "open", folder.string());
  if (::fsync(fd.get()) != 0) Fail(path, "fsync", folder.string());
}

template <typename Steps>
void RemovingTheTemporaryOnFailure(const fs::path& temp, Steps steps) {
  try {
    steps();
  } catch (...) {
    ::unlink(temp.c_str());
    throw;
  }
}

}  // namespace

fs::path AtomicTempPath(const fs::path& path) {
  return FolderOf(path) / ("." + path.filename().string() + ".tmp");
}

void WriteFileAtomically(const fs::path& path, std::string_view bytes) {
  const fs::path temp = AtomicTempPath(path);
  RemovingTheTemporaryOnFailure(temp, [&] {
    WriteAndSync(path, temp, bytes);
    Publish(path, temp);
  });
}

void WriteFileAtomically(const fs::path& path, const std::function<void(const fs::path& temp)>& write_temp) {
  const fs::path temp = AtomicTempPath(path);
  RemovingTheTemporaryOnFailure(temp, [&] {
    write_temp(temp);
    SyncFile(path, temp);
    Publish(path, temp);
  });
}

}  // namespace swarmtwin
