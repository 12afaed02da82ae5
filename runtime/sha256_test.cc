#include "runtime/sha256.h"

#include <gtest/gtest.h>

#include <random>

namespace r3dm {
namespace {

TEST(Sha256, KnownVectors) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256_hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

// The processor's SHA instructions (where it has them) and the portable rounds give the same
// digests, for every length around the block size and for input fed in uneven pieces.
TEST(Sha256, AcceleratedAndPortableAgree) {
  std::mt19937 rng(3);
  std::string data(5000, '\0');
  for (char& c : data) c = char(rng());
  for (size_t n = 0; n < data.size(); n += (n < 300 ? 1 : 97)) {
    Sha256 a, b = Sha256::portable();
    size_t at = 0;
    while (at < n) {  // pieces of 0 to 150 bytes
      const size_t take = std::min(n - at, size_t(rng() % 151));
      a.update(data.data() + at, take);
      b.update(data.data() + at, take);
      at += take;
    }
    const std::string ha = a.hex(), hb = b.hex();
    ASSERT_EQ(ha, hb) << "length " << n;
    ASSERT_EQ(ha, sha256_hex(std::string_view(data.data(), n))) << "length " << n;
  }
  if (!Sha256::accelerated()) GTEST_SKIP() << "no SHA instructions here: the portable path only";
}

}  // namespace
}  // namespace r3dm
