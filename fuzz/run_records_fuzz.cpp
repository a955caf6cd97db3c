// The readers of a run folder's records (`uavsim render`, `train`, `export`): the input's parts
// are telemetry.csv, towers.csv, contents.csv and events.csv. A malformed record is a
// RunFolderError, what `uavsim` answers with exit status 2; anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <functional>

#include "fuzz_input.h"
#include "uavsim/records/run_folder.h"

namespace {

void Read(const std::function<void()>& reader) {
  try {
    reader();
  } catch (const uavsim::records::RunFolderError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace records = uavsim::records;
  std::vector<std::string> parts = uavsim::fuzz::Parts(data, size);
  parts.resize(4);
  const auto telemetry = uavsim::fuzz::Scratch("telemetry.csv", parts[0]);
  const auto towers = uavsim::fuzz::Scratch("towers.csv", parts[1]);
  const auto contents = uavsim::fuzz::Scratch("contents.csv", parts[2]);
  const auto events = uavsim::fuzz::Scratch("events.csv", parts[3]);
  Read([&] { records::ReadFleetTrack(telemetry); });
  Read([&] { records::ReadFleetEnergy(telemetry); });
  Read([&] { records::ReadTowerFrames(towers, 5); });
  Read([&] { records::ReadCaptures(contents); });
  Read([&] { records::ReadRegionHistory(events); });
  return 0;
}
