// A fuzz smoke run without libFuzzer: each corpus file, then a fixed number of deterministic
// mutations of it (byte flips, insertions, deletions, splices), through the target. The real
// coverage-guided run is ./dev fuzz.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s CORPUS_DIR MUTATIONS_PER_FILE\n", argv[0]);
    return 2;
  }
  std::vector<std::string> corpus;
  for (const auto& e : std::filesystem::directory_iterator(argv[1])) {
    std::ifstream f(e.path(), std::ios::binary);
    std::ostringstream s;
    s << f.rdbuf();
    corpus.push_back(s.str());
  }
  std::sort(corpus.begin(), corpus.end());
  const int n = std::atoi(argv[2]);
  std::mt19937 rng(12345);
  size_t runs = 0;
  static const char kTokens[] = "[]{}\"'=#,.\n<>/!-0123456789eEnaif \t\\";
  for (const std::string& base : corpus) {
    LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(base.data()), base.size());
    ++runs;
    for (int i = 0; i < n; ++i) {
      std::string s = base;
      const int edits = 1 + int(rng() % 8);
      for (int k = 0; k < edits && !s.empty(); ++k) {
        const size_t at = rng() % s.size();
        switch (rng() % 5) {
          case 0:
            s[at] = char(rng() % 256);
            break;
          case 1:
            s.insert(at, 1, kTokens[rng() % (sizeof kTokens - 1)]);
            break;
          case 2:
            s.erase(at, 1 + rng() % 8);
            break;
          case 3:
            s.insert(at, corpus[rng() % corpus.size()].substr(0, 1 + rng() % 64));
            break;
          default:
            s = s.substr(0, at);
            break;
        }
      }
      LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(s.data()), s.size());
      ++runs;
    }
  }
  std::printf("fuzz smoke: %zu inputs, no crash\n", runs);
  return 0;
}
