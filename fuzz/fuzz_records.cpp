// The readers of a run's records: forces.csv (read_load_record), breaks.csv (read_break_record)
// and the CSV columns of the analysis files (read_csv_columns). The first byte chooses the
// reader, the rest is the file. A record or an InputError.
#include <cstddef>
#include <cstdint>

#include "fuzz_input.hpp"
#include "icedem/io/input_error.hpp"
#include "icedem/io/records.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string path = icedem::fuzz::as_file(data + 1, size - 1, "record.csv");
  try {
    switch (data[0] % 4) {
      case 0:
        (void)icedem::read_load_record(path, "");
        break;
      case 1:
        (void)icedem::read_load_record(path, "cone");
        break;
      case 2:
        (void)icedem::read_break_record(path);
        break;
      default:
        (void)icedem::read_csv_columns(path, {"time_s", "force_N", "interval_s"});
        break;
    }
  } catch (const icedem::InputError&) {
  }
  return 0;
}
