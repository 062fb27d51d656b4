// Whole-file reads with size limits, and atomic writes: a temporary file in the target's
// folder, fsync, rename over the target, fsync of the folder (POSIX rename is atomic within
// one file system, so a reader sees the old file or the new one, never a partial one).
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <mutex>
#include <set>

#include "io_internal.h"

namespace curvify {
namespace io {

namespace fs = std::filesystem;

namespace {

std::string errno_text() {
  return std::strerror(errno);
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

 private:
  int fd_;
};

}  // namespace

void read_exact(int fd, std::uint64_t offset, std::uint8_t* out, std::size_t length,
                const std::string& what) {
  std::size_t done = 0;
  while (done < length) {
    const std::size_t chunk = std::min<std::size_t>(length - done, std::size_t(1) << 30);
    const ssize_t n = ::pread(fd, out + done, chunk, off_t(offset + done));
    if (n < 0) {
      if (errno == EINTR) continue;
      throw Error(ErrorKind::io, {what, ""}, "cannot read: " + errno_text());
    }
    if (n == 0)
      throw Error(ErrorKind::io, {what, ""}, "file ended early (it changed while being read?)");
    done += std::size_t(n);
  }
}

std::vector<std::uint8_t> read_file(const fs::path& file, std::uint64_t max_bytes,
                                    const std::string& what) {
  // O_NONBLOCK: opening a FIFO would otherwise wait for a writer (no effect on files).
  Fd fd(::open(file.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK));
  if (fd.get() < 0) {
    if (errno == ENOENT) throw Error(ErrorKind::io, {what, ""}, "file not found");
    throw Error(ErrorKind::io, {what, ""}, "cannot open: " + errno_text());
  }
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0)
    throw Error(ErrorKind::io, {what, ""}, "cannot stat: " + errno_text());
  if (S_ISDIR(st.st_mode)) throw Error(ErrorKind::io, {what, ""}, "is a directory, not a file");
  if (!S_ISREG(st.st_mode)) throw Error(ErrorKind::io, {what, ""}, "is not a regular file");
  const auto size = std::uint64_t(st.st_size);
  if (size > max_bytes)
    throw Error(ErrorKind::budget, {what, ""},
                "file is " + std::to_string(size) + " bytes, more than the limit of " +
                    std::to_string(max_bytes),
                Limit::bytes);
  std::vector<std::uint8_t> bytes(size);
  read_exact(fd.get(), 0, bytes.data(), bytes.size(), what);
  return bytes;
}

MappedFile::MappedFile(const fs::path& file, std::uint64_t max_bytes, const std::string& what,
                       Access access) {
  // O_NONBLOCK: opening a FIFO would otherwise wait for a writer (no effect on files).
  Fd fd(::open(file.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK));
  if (fd.get() < 0) {
    if (errno == ENOENT) throw Error(ErrorKind::io, {what, ""}, "file not found");
    throw Error(ErrorKind::io, {what, ""}, "cannot open: " + errno_text());
  }
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0)
    throw Error(ErrorKind::io, {what, ""}, "cannot stat: " + errno_text());
  if (S_ISDIR(st.st_mode)) throw Error(ErrorKind::io, {what, ""}, "is a directory, not a file");
  if (!S_ISREG(st.st_mode)) throw Error(ErrorKind::io, {what, ""}, "is not a regular file");
  const auto size = std::uint64_t(st.st_size);
  if (size > max_bytes)
    throw Error(ErrorKind::budget, {what, ""},
                "file is " + std::to_string(size) + " bytes, more than the limit of " +
                    std::to_string(max_bytes),
                Limit::bytes);
  if (size == 0) return;
  void* p = ::mmap(nullptr, std::size_t(size), PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd.get(), 0);
  if (p == MAP_FAILED) throw Error(ErrorKind::io, {what, ""}, "cannot map: " + errno_text());
  data_ = static_cast<const std::uint8_t*>(p);
  size_ = std::size_t(size);
  if (access == Access::sequential) ::madvise(p, size_, MADV_SEQUENTIAL);
}

MappedFile::~MappedFile() {
  if (data_ != nullptr) ::munmap(const_cast<std::uint8_t*>(data_), size_);
}

MappedFile::MappedFile(MappedFile&& other) noexcept : data_(other.data_), size_(other.size_) {
  other.data_ = nullptr;
  other.size_ = 0;
}

MappedFile& MappedFile::operator=(MappedFile&& other) noexcept {
  if (this != &other) {
    if (data_ != nullptr) ::munmap(const_cast<std::uint8_t*>(data_), size_);
    data_ = other.data_;
    size_ = other.size_;
    other.data_ = nullptr;
    other.size_ = 0;
  }
  return *this;
}

namespace {

constexpr std::size_t kBufferSize = std::size_t(1) << 20;
std::atomic<unsigned> temp_counter{0};

// The temporary files that exist now. Creating, renaming and removing one happens under the
// lock, so exit_removing_temporary_files (which keeps the lock until the process is gone) sees
// every one and no new one can appear after it has looked.
std::mutex temporaries_mutex;
std::set<std::string>& temporaries() {
  static auto* names = new std::set<std::string>;  // never destroyed: usable during exit
  return *names;
}

void write_all(int fd, const std::uint8_t* p, std::size_t n, const fs::path& file) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, std::min<std::size_t>(n, std::size_t(1) << 30));
    if (w < 0) {
      if (errno == EINTR) continue;
      throw Error(ErrorKind::io, {file.string(), ""}, "cannot write: " + errno_text());
    }
    p += w;
    n -= std::size_t(w);
  }
}

}  // namespace

AtomicFile::AtomicFile(fs::path target) : target_(std::move(target)) {
  const fs::path folder = target_.parent_path().empty() ? fs::path(".") : target_.parent_path();
  std::error_code ec;
  if (fs::is_directory(target_, ec))
    throw Error(ErrorKind::io, {target_.string(), ""}, "cannot write: it is a directory");
  // A hidden name in the same folder, unique per process and call.
  temp_ = folder / ("." + target_.filename().string() + ".tmp" + std::to_string(::getpid()) + "." +
                    std::to_string(temp_counter++));
  int open_errno = 0;
  {
    std::lock_guard lock(temporaries_mutex);
    fd_ = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd_ >= 0)
      temporaries().insert(temp_.string());
    else
      open_errno = errno;
  }
  if (fd_ < 0)
    throw Error(
        ErrorKind::io, {target_.string(), ""},
        "cannot create a temporary file in " + folder.string() + ": " + std::strerror(open_errno));
  buffer_.reserve(kBufferSize);
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) {
    ::close(fd_);
    std::lock_guard lock(temporaries_mutex);
    ::unlink(temp_.c_str());
    temporaries().erase(temp_.string());
  }
}

void AtomicFile::flush() {
  write_all(fd_, buffer_.data(), buffer_.size(), target_);
  buffer_.clear();
}

void AtomicFile::write(std::span<const std::uint8_t> bytes) {
  if (bytes.size() >= kBufferSize / 4) {
    flush();
    write_all(fd_, bytes.data(), bytes.size(), target_);
    return;
  }
  if (buffer_.size() + bytes.size() > kBufferSize) flush();
  buffer_.insert(buffer_.end(), bytes.begin(), bytes.end());
}

void AtomicFile::write_zeros(std::size_t n) {
  static const std::uint8_t zeros[64] = {};
  while (n > 0) {
    const std::size_t k = std::min(n, sizeof zeros);
    write({zeros, k});
    n -= k;
  }
}

void AtomicFile::commit() {
  flush();
  if (::fsync(fd_) != 0)
    throw Error(ErrorKind::io, {target_.string(), ""}, "cannot sync: " + errno_text());
  const bool closed = ::close(fd_) == 0;
  const std::string close_error = closed ? "" : errno_text();
  fd_ = -1;
  std::string rename_error;
  {
    std::lock_guard lock(temporaries_mutex);
    if (!closed || ::rename(temp_.c_str(), target_.c_str()) != 0) {
      if (closed) rename_error = errno_text();
      ::unlink(temp_.c_str());
    }
    temporaries().erase(temp_.string());
  }
  if (!closed) throw Error(ErrorKind::io, {target_.string(), ""}, "cannot close: " + close_error);
  if (!rename_error.empty())
    throw Error(ErrorKind::io, {target_.string(), ""}, "cannot replace: " + rename_error);
  // Make the rename itself durable.
  const fs::path folder = target_.parent_path().empty() ? fs::path(".") : target_.parent_path();
  Fd dir(::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (dir.get() >= 0) ::fsync(dir.get());
}

}  // namespace io

void exit_removing_temporary_files(int code) {
  io::temporaries_mutex.lock();  // never unlocked: no write may create or rename a file now
  for (const std::string& name : io::temporaries()) ::unlink(name.c_str());
  ::_exit(code);
}

void write_file_atomically(const std::filesystem::path& file, std::span<const std::uint8_t> bytes) {
  io::AtomicFile out(file);
  out.write(bytes);
  out.commit();
}

}  // namespace curvify
