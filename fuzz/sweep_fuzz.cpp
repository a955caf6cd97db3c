// The sweep file loader (`uavsim sweep FILE`): a malformed file is a SweepError, what `uavsim`
// answers with exit status 2; anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include "fuzz_input.h"
#include "uavsim/sweep/sweep.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path file =
      uavsim::fuzz::Scratch("sweep.toml", std::string(reinterpret_cast<const char*>(data), size));
  try {
    uavsim::sweep::LoadSweepFile(file);
  } catch (const uavsim::sweep::SweepError&) {
  }
  return 0;
}
