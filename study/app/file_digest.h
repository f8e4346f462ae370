#pragma once

// SHA-256 digests of strings and files, and the file operations an output
// needs to treat what it reads back as untrusted: files opened without
// following a symbolic link, copies that are checked against a digest as
// they are written, folders that must be plain folders.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

struct evp_md_ctx_st;

namespace mfstudy::study {

/// SHA-256 (OpenSSL's EVP interface), fed piece by piece.
class Sha256 {
 public:
  Sha256();
  ~Sha256();
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;
  void Add(const void* data, size_t size);
  /// `s` with its length first, so ("ab", "c") and ("a", "bc") differ.
  void AddPiece(const std::string& s);
  /// The digest in lower-case hex (64 characters); ends the digest.
  std::string Hex();

 private:
  evp_md_ctx_st* ctx_;
};

/// The SHA-256 of `s`, in hex.
std::string CalcSha256(const std::string& s);

/// What a file is, as an entry of the run cache records it.
struct FileDigest {
  std::uint64_t size_bytes{0};
  std::string sha256;
  bool operator==(const FileDigest& o) const {
    return size_bytes == o.size_bytes && sha256 == o.sha256;
  }
};

/// The size and SHA-256 of the regular file at `path`, opened without
/// following a symbolic link in its last component.
/// @throws std::runtime_error naming the file if it cannot be opened, is a
///         link, a folder or anything but a regular file, or a read fails.
FileDigest CalcFileDigest(const std::filesystem::path& path);

/// Copies the regular file `from` (not followed if it is a link) to a new
/// file `to` (which must not exist), hashing the bytes as they are written:
/// what lands at `to` is exactly what was checked.
/// @throws std::runtime_error, with `to` removed, if `from` is not a regular
///         file, a read or write fails, or the bytes are not `expected`.
void CopyVerified(const std::filesystem::path& from,
                  const std::filesystem::path& to, const FileDigest& expected);

/// Whether `path` is a folder itself, not a symbolic link to one.
bool IsPlainFolder(const std::filesystem::path& path);

}  // namespace mfstudy::study
