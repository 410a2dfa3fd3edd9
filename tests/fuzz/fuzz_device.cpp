// libFuzzer target: the device-file loader (YAML, units, plausibility bounds,
// geometry checks) on arbitrary text. Relative curve paths resolve inside an
// empty folder, so a mutated path never reads a file of this machine.
#include <cstdint>
#include <filesystem>
#include <string_view>

#include "fuzz_target.hpp"
#include "microcomp/pipeline/device.hpp"

namespace {

const std::filesystem::path& empty_folder() {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() / "microcomp-fuzz-empty";
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  microcomp::fuzz::expect_input_error_or_success(text, [](std::string_view t) {
    (void)microcomp::pipeline::parse_device(t, "fuzz.yaml", empty_folder());
  });
  return 0;
}
