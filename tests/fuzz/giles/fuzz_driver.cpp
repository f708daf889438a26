// Plain driver for the compiler's fuzz entry point (any compiler): runs every seed in the corpus
// folder, then a fixed number of deterministic mutations of them (byte flips, token insertions,
// truncations, duplications). A crash or hang fails the test; nothing else is asserted.
// With SHARD and SHARDS it runs only the inputs whose index is SHARD modulo SHARDS (the mutations
// are still all generated, so the shards together run exactly the unsharded inputs): ctest runs
// the shards in parallel.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace {

void run(const std::string& s) {
  LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(s.data()), s.size());
}

struct Rng {
  uint64_t state;
  uint64_t next() {
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    return state;
  }
  size_t below(size_t n) { return n ? static_cast<size_t>(next() % n) : 0; }
};

std::string mutate(const std::string& in, Rng& rng) {
  static const char* kTokens[] = {"(", ")", "{", "}", ";", ",", "#define X X X\n", "#include \"fuzz.sl\"\n",
                                  "#if", "#endif\n", "illuminance(P) {", "float", "color", "[", "]", "\"",
                                  "/*", "##", "#", "return", "break 3;", "?", ":", "=", "+=", "^", ".",
                                  "1e999", "-", "texture(", "uniform", "varying", "output", "extern"};
  std::string s = in;
  int edits = 1 + static_cast<int>(rng.below(4));
  for (int e = 0; e < edits; ++e) {
    switch (rng.below(5)) {
      case 0:
        if (!s.empty()) s[rng.below(s.size())] = static_cast<char>(rng.below(256));
        break;
      case 1: {
        const char* t = kTokens[rng.below(sizeof kTokens / sizeof kTokens[0])];
        s.insert(rng.below(s.size() + 1), t);
        break;
      }
      case 2:
        if (!s.empty()) s.erase(rng.below(s.size()), 1 + rng.below(16));
        break;
      case 3:
        s = s.substr(0, rng.below(s.size() + 1));
        break;
      default: {
        if (s.empty()) break;
        size_t a = rng.below(s.size()), n = 1 + rng.below(64);
        std::string piece = s.substr(a, n);
        s.insert(rng.below(s.size() + 1), piece);
      }
    }
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s CORPUS_DIR [MUTATIONS [SHARD SHARDS]]\n", argv[0]);
    return 2;
  }
  int mutations = argc > 2 ? std::atoi(argv[2]) : 2000;
  int shard = argc > 4 ? std::atoi(argv[3]) : 0, shards = argc > 4 ? std::atoi(argv[4]) : 1;
  if (shards < 1 || shard < 0 || shard >= shards) {
    std::fprintf(stderr, "bad shard %d of %d\n", shard, shards);
    return 2;
  }
  size_t index = 0, ran = 0;
  auto run_mine = [&](const std::string& s) {
    if (index++ % static_cast<size_t>(shards) == static_cast<size_t>(shard)) {
      run(s);
      ++ran;
    }
  };
  std::vector<std::string> seeds;
  std::vector<std::filesystem::path> paths;
  for (const auto& e : std::filesystem::directory_iterator(argv[1])) paths.push_back(e.path());
  std::sort(paths.begin(), paths.end());
  for (const auto& p : paths) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    seeds.push_back(ss.str());
    run_mine(seeds.back());
  }
  if (seeds.empty()) {
    std::fprintf(stderr, "no seeds in %s\n", argv[1]);
    return 2;
  }
  Rng rng{0x9E3779B97F4A7C15ull};
  for (int i = 0; i < mutations; ++i) run_mine(mutate(seeds[rng.below(seeds.size())], rng));
  std::printf("giles fuzz driver: shard %d of %d: ran %zu of %zu inputs (%zu seeds, %d mutations), "
              "no crash\n",
              shard, shards, ran, index, seeds.size(), mutations);
  return 0;
}
