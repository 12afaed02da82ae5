#pragma once
// SHA-256 (FIPS 180-4), for lock files and plan hashes.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace r3dm {

class Sha256 {
 public:
  Sha256();
  void update(const void* data, size_t n);
  void update(std::string_view s) { update(s.data(), s.size()); }
  std::string hex();  // finishes; the object is spent afterwards

  // The same digest without the processor's SHA instructions (tests compare the two paths).
  static Sha256 portable();
  // Whether this processor has them (x86 SHA extensions): then they hash, 5 to 10 times faster.
  static bool accelerated();

 private:
  using Blocks = void (*)(uint32_t* h, const uint8_t* p, size_t n);
  explicit Sha256(Blocks blocks);
  Blocks blocks_;  // n whole 64-byte blocks into h
  uint32_t h_[8];
  uint8_t buf_[64];
  size_t len_ = 0;
  uint64_t total_ = 0;
};

std::string sha256_hex(std::string_view data);
// Empty string if the file cannot be read or is not a regular file (after symbolic links).
std::string sha256_file(const std::filesystem::path& file);

}  // namespace r3dm
