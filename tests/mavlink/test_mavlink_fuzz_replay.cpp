// tests/mavlink/test_mavlink_fuzz_replay.cpp: replays the libFuzzer seed corpus
// (fuzz/corpus/mavlink_parser) and every input a fuzzing run found worth keeping
// (fuzz/regressions/mavlink_parser) through the harness itself (fuzz/fuzz_mavlink_parser.cpp,
// linked in), so its properties are checked on every CTest run without clang. A broken
// property traps (the test crashes, CTest reports it failed).
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

int main() {
  namespace fs = std::filesystem;
  std::size_t inputs = 0;
  for (const char* dir : {ACT_FUZZ_CORPUS_DIR, ACT_FUZZ_REGRESSION_DIR}) {
    ACT_CHECK(fs::is_directory(dir));
    if (!fs::is_directory(dir)) continue;
    for (const auto& e : fs::directory_iterator(dir)) {
      if (!e.is_regular_file() || e.path().filename().string()[0] == '.') continue;
      std::ifstream in(e.path(), std::ios::binary);
      const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      ACT_CHECK(LLVMFuzzerTestOneInput(bytes.data(), bytes.size()) == 0);
      ++inputs;
    }
  }
  std::printf("replayed %zu inputs\n", inputs);
  ACT_CHECK(inputs >= 20);
  return act::test::finish();
}
