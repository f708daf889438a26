// Plain corpus driver (any compiler): runs the fuzz entry over every file of the seed corpus and
// a deterministic set of mutations of them (byte flips, deletions, insertions of tokens).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s CORPUS_DIR [MUTATIONS]\n", argv[0]);
    return 2;
  }
  int mutations = argc > 2 ? std::atoi(argv[2]) : 1000;
  std::vector<std::string> seeds;
  for (const auto& e : std::filesystem::directory_iterator(argv[1])) {
    std::ifstream f(e.path(), std::ios::binary);
    std::stringstream ss;
    ss << f.rdbuf();
    seeds.push_back(ss.str());
  }
  if (seeds.empty()) {
    std::fprintf(stderr, "empty corpus\n");
    return 2;
  }
  const char* tokens[] = {" if ", " loop ", " break 3", " 999999", " -1", " \"", "\n.main\n", "\n.init ",
                          " $t0", " call noise_fp", "\nreturn\n", " fnenter \"f\" 0", "[99999999]", " nan"};
  std::mt19937 rng(20261212);
  for (const auto& s : seeds) LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(s.data()), s.size());
  for (int k = 0; k < mutations; ++k) {
    std::string t = seeds[rng() % seeds.size()];
    int edits = 1 + static_cast<int>(rng() % 5);
    for (int e = 0; e < edits && !t.empty(); ++e) {
      std::size_t pos = rng() % t.size();
      switch (rng() % 4) {
        case 0: t[pos] = static_cast<char>(rng() & 0xff); break;
        case 1: t.erase(pos, 1 + rng() % 16); break;
        case 2: t.insert(pos, tokens[rng() % (sizeof tokens / sizeof tokens[0])]); break;
        default: {
          std::size_t a = rng() % t.size(), b = rng() % t.size();
          std::swap(t[a], t[b]);
        }
      }
    }
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(t.data()), t.size());
  }
  std::printf("slander fuzz driver: %zu seeds, %d mutations, no crash\n", seeds.size(), mutations);
  return 0;
}
