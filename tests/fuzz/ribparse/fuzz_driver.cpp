// Plain driver for the fuzz entry point, built with any compiler and run as a test: every seed
// in the corpus, then deterministic mutations of them (bit flips, byte insertions and
// deletions, splices, binary token bytes, random bytes).
#include <cstdint>
#include <cstdio>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace {

void run(const std::string& s) {
  LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(s.data()), s.size());
}

std::string mutate(std::mt19937& rng, std::string s, const std::vector<std::string>& seeds) {
  static const unsigned char specials[] = {'[', ']', '"', '#', '\\', '\n', 0200, 0210, 0220,
                                           0240, 0243, 0244, 0245, 0246, 0310, 0313, 0314, 0315,
                                           0317, 0300, 0377, 0};
  int edits = 1 + int(rng() % 6);
  for (int e = 0; e < edits; ++e) {
    size_t pos = s.empty() ? 0 : rng() % s.size();
    switch (rng() % 7) {
      case 0:
        if (!s.empty()) s[pos] = char(s[pos] ^ (1 << (rng() % 8)));
        break;
      case 1: s.insert(pos, 1, char(specials[rng() % sizeof specials])); break;
      case 2:
        if (!s.empty()) s.erase(pos, 1 + rng() % 8);
        break;
      case 3: {
        const std::string& other = seeds[rng() % seeds.size()];
        if (!other.empty()) {
          size_t from = rng() % other.size();
          s.insert(pos, other.substr(from, 1 + rng() % 64));
        }
        break;
      }
      case 4: s.insert(pos, std::to_string(int(rng())) + " "); break;
      case 5:
        if (!s.empty()) s.resize(pos);
        break;
      default:
        for (int k = 0; k < 8; ++k) s.insert(s.begin() + long(std::min(pos, s.size())), char(rng()));
    }
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s CORPUS_DIR [MUTATIONS]\n", argv[0]);
    return 2;
  }
  int mutations = argc > 2 ? std::atoi(argv[2]) : 3000;
  std::vector<std::string> seeds;
  std::vector<std::filesystem::path> paths;
  for (auto& e : std::filesystem::directory_iterator(argv[1])) paths.push_back(e.path());
  std::sort(paths.begin(), paths.end());
  for (auto& p : paths) {
    std::ifstream f(p, std::ios::binary);
    std::stringstream ss;
    ss << f.rdbuf();
    seeds.push_back(ss.str());
    run(seeds.back());
  }
  if (seeds.empty()) {
    std::fprintf(stderr, "empty corpus\n");
    return 2;
  }
  std::mt19937 rng(20261212);
  for (int i = 0; i < mutations; ++i) run(mutate(rng, seeds[size_t(i) % seeds.size()], seeds));
  for (int i = 0; i < 200; ++i) {  // pure noise
    std::string noise(rng() % 512, '\0');
    for (char& c : noise) c = char(rng());
    run(noise);
  }
  std::printf("ran %zu seeds and %d mutated inputs\n", seeds.size(), mutations + 200);
  return 0;
}
