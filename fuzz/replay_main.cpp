// fuzz/replay_main.cpp: the driver that replays fuzz inputs through a harness without
// libFuzzer, compiled with the project's normal compiler (g++, and under ASan+UBSan with the
// asan preset). Linked with one fuzz/fuzz_<name>.cpp, it calls its LLVMFuzzerTestOneInput
// once on every file given, directories read recursively in name order: CTest runs it on
// fuzz/regressions/<name>/ (every input that ever failed) and fuzz/corpus/<name>/ (the seeds).
//
//   fuzz_<name>_replay PATH...     exit 0 when every input returned; a finding aborts
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  std::vector<fs::path> files;
  for (int i = 1; i < argc; ++i) {
    const fs::path p(argv[i]);
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
      for (const auto& e : fs::recursive_directory_iterator(p))
        if (e.is_regular_file()) files.push_back(e.path());
    } else if (fs::is_regular_file(p, ec)) {
      files.push_back(p);
    } else {
      std::fprintf(stderr, "replay: %s: no such file or directory\n", argv[i]);
      return 1;
    }
  }
  std::sort(files.begin(), files.end());
  std::size_t bytes = 0;
  for (const fs::path& f : files) {
    std::ifstream in(f, std::ios::binary);
    const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!in.good() && !in.eof()) {
      std::fprintf(stderr, "replay: cannot read %s\n", f.string().c_str());
      return 1;
    }
    std::printf("replay: %s (%zu bytes)\n", f.string().c_str(), data.size());
    std::fflush(stdout);  // a crash report then follows the name of its input
    // A copy of exactly `size` bytes: ASan sees a read past the end, as under libFuzzer.
    std::vector<std::uint8_t> buf(data.begin(), data.end());
    LLVMFuzzerTestOneInput(buf.empty() ? nullptr : buf.data(), buf.size());
    bytes += data.size();
  }
  std::printf("replay: %zu inputs, %zu bytes, no finding\n", files.size(), bytes);
  return 0;
}
