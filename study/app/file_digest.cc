#include "study/app/file_digest.h"

#include <fcntl.h>
#include <openssl/evp.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <system_error>
#include <vector>

namespace mfstudy::study {
namespace {

namespace fs = std::filesystem;

// A file descriptor closed when it goes out of scope.
class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

[[noreturn]] void FailFile(const fs::path& path, const std::string& what) {
  throw std::runtime_error(path.string() + ": " + what);
}

// `path` opened for reading, refused unless it is a regular file; a link
// in its last component is not followed (O_NOFOLLOW fails with ELOOP).
int OpenRegularForReading(const fs::path& path) {
  const int fd = open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) {
    if (errno == ELOOP) FailFile(path, "is a symbolic link, not a file");
    FailFile(path, std::string("cannot open: ") + std::strerror(errno));
  }
  struct stat st {};
  if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    close(fd);
    FailFile(path, S_ISDIR(st.st_mode) ? "is a folder, not a file"
                                       : "is not a regular file");
  }
  return fd;
}

// Reads `fd` to its end in blocks, handing each to `sink`.
template <typename Sink>
void ReadAll(int fd, const fs::path& path, Sink&& sink) {
  std::vector<char> buffer(1 << 16);
  for (;;) {
    const ssize_t got = read(fd, buffer.data(), buffer.size());
    if (got == 0) return;
    if (got < 0) {
      if (errno == EINTR) continue;
      FailFile(path, std::string("read failed: ") + std::strerror(errno));
    }
    sink(buffer.data(), static_cast<size_t>(got));
  }
}

}  // namespace

Sha256::Sha256() : ctx_(EVP_MD_CTX_new()) {
  if (!ctx_ || EVP_DigestInit_ex(ctx_, EVP_sha256(), nullptr) != 1) {
    EVP_MD_CTX_free(ctx_);
    throw std::runtime_error("SHA-256: OpenSSL cannot start a digest");
  }
}

Sha256::~Sha256() { EVP_MD_CTX_free(ctx_); }

void Sha256::Add(const void* data, size_t size) {
  if (EVP_DigestUpdate(ctx_, data, size) != 1)
    throw std::runtime_error("SHA-256: OpenSSL digest failed");
}

void Sha256::AddPiece(const std::string& s) {
  const std::string size = std::to_string(s.size()) + ":";
  Add(size.data(), size.size());
  Add(s.data(), s.size());
}

std::string Sha256::Hex() {
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int size = 0;
  if (EVP_DigestFinal_ex(ctx_, md, &size) != 1)
    throw std::runtime_error("SHA-256: OpenSSL digest failed");
  static const char kHex[] = "0123456789abcdef";
  std::string hex;
  for (unsigned int i = 0; i < size; ++i) {
    hex += kHex[md[i] >> 4];
    hex += kHex[md[i] & 15];
  }
  return hex;
}

std::string CalcSha256(const std::string& s) {
  Sha256 sha;
  sha.Add(s.data(), s.size());
  return sha.Hex();
}

FileDigest CalcFileDigest(const fs::path& path) {
  const Fd fd(OpenRegularForReading(path));
  Sha256 sha;
  FileDigest d;
  ReadAll(fd.get(), path, [&](const char* data, size_t size) {
    sha.Add(data, size);
    d.size_bytes += size;
  });
  d.sha256 = sha.Hex();
  return d;
}

void CopyVerified(const fs::path& from, const fs::path& to,
                  const FileDigest& expected) {
  const Fd in(OpenRegularForReading(from));
  // O_EXCL: never through a link or over a file already there.
  const Fd out(open(to.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644));
  if (out.get() < 0)
    FailFile(to, std::string("cannot create: ") + std::strerror(errno));
  Sha256 sha;
  std::uint64_t size = 0;
  try {
    ReadAll(in.get(), from, [&](const char* data, size_t n) {
      sha.Add(data, n);
      size += n;
      for (size_t done = 0; done < n;) {
        const ssize_t put = write(out.get(), data + done, n - done);
        if (put < 0 && errno == EINTR) continue;
        if (put <= 0)
          FailFile(to, std::string("cannot write: ") + std::strerror(errno));
        done += static_cast<size_t>(put);
      }
    });
  } catch (...) {
    unlink(to.c_str());
    throw;
  }
  const FileDigest got{size, sha.Hex()};
  if (got == expected) return;
  unlink(to.c_str());
  FailFile(from, "its bytes (" + std::to_string(got.size_bytes) +
                     " bytes, SHA-256 " + got.sha256.substr(0, 12) +
                     ") are not those recorded (" +
                     std::to_string(expected.size_bytes) + " bytes, " +
                     expected.sha256.substr(0, 12) + ")");
}

bool IsPlainFolder(const fs::path& path) {
  std::error_code ec;
  return fs::is_directory(fs::symlink_status(path, ec));
}

}  // namespace mfstudy::study
