// libFuzzer target: the CSV reader of measured curves and reference tables,
// every cell read as a number in its header's unit.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "fuzz_target.hpp"
#include "microcomp/pipeline/csv.hpp"

namespace {

void read_every_cell(std::string_view text) {
  const auto table = microcomp::pipeline::CsvTable::parse(text, "fuzz.csv");
  for (std::size_t row = 0; row < table.rows(); ++row) {
    for (const auto& cell : table.header()) {
      const std::string name = cell.substr(0, cell.find('['));
      std::string column = name;
      while (!column.empty() && column.back() == ' ') column.pop_back();
      if (!table.has_column(column)) continue;
      try {
        const double x = table.number(row, column);
        if (!std::isfinite(x)) {
          std::fprintf(stderr, "fuzz: CsvTable::number returned a non-finite value\n");
          std::abort();
        }
        (void)table.printed_decimals(row, column);
      } catch (const microcomp::InputError&) {
        // A cell that is not a number is reported per cell; go on.
      }
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  microcomp::fuzz::expect_input_error_or_success(text, read_every_cell);
  return 0;
}
