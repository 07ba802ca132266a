// libFuzzer target: the scene reader (docs/sph.md "Running it"). Each input is a scene's TOML text, then
// NUL-separated --set items ("key=value"), mutated from the seeds in sph/fuzz/corpus/scene/ (the
// scenes/*.toml files, some with sets). It is read the way `diskgrav sph` reads a scene file and a
// restart's sets: overlaid on the compiled-in default, every --set applied, every section read and
// range-checked, the gravity solver's config validated (nothing is allocated: no solver is built).
// Bad text or a bad value must end in an InputError, one line; anything else (a crash, a sanitizer
// report, another exception) is a finding.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "diskgrav/error.hpp"
#include "diskgrav/sph/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> pieces;
  for (std::size_t start = 0;;) {
    const std::size_t end = input.find('\0', start);
    pieces.push_back(input.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  const std::vector<std::string> sets(pieces.begin() + 1, pieces.end());
  try {
    const diskgrav::sph::Scene scene = diskgrav::sph::scene_from_text(pieces[0], sets);
    if (scene.text.empty()) __builtin_trap();  // a scene read keeps its merged text for the snapshots
  } catch (const diskgrav::InputError&) {
    // refused with one line: the expected outcome for a bad scene
  }
  try {
    diskgrav::sph::check_restart_sets(sets);
  } catch (const diskgrav::InputError&) {
  }
  return 0;
}
