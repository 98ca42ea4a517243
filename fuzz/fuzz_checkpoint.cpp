// The checkpoint reader against a scenario (load_checkpoint into the model of a small sheet, the
// one fuzz/corpus/checkpoint was made from): a restored state, or a CheckpointError (or an
// InputError) naming the file. An input of even size gets its length field and its checksum
// made right first, so that mutations of the body reach the reader's checks of the body (one of
// odd size is read as it is, for the checks of the length and the checksum).
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>

#include "fuzz_input.hpp"
#include "icedem/io/checkpoint.hpp"
#include "icedem/io/input_error.hpp"
#include "icedem/math/fnv.hpp"
#include "icedem/scenario/model.hpp"
#include "icedem/scenario/scenario.hpp"

namespace {

icedem::Model& model() {
  static icedem::Model m = [] {
    const icedem::Scenario s = icedem::load_scenario(
        ICEDEM_SOURCE_DIR "/tests/data/tiny-cone.toml",
        icedem::parse_overrides({"ice.length=0.2", "ice.width=0.15", "run.threads=1"}));
    return icedem::build_model(s, 1);
  }();
  return m;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  icedem::Model& m = model();
  std::string bytes(reinterpret_cast<const char*>(data), size);
  // the format (io/checkpoint.cpp): 8 magic bytes, 4 + 4 bytes of version, 8 of total length,
  // ..., 8 of FNV-1a checksum of all before it
  constexpr std::size_t length_at = 16, checksum = 8;
  if (size >= length_at + 8 + checksum && size % 2 == 0) {
    const std::uint64_t length = size;
    std::memcpy(bytes.data() + length_at, &length, sizeof length);
    icedem::Fnv1a f;
    f.bytes(bytes.data(), size - checksum);
    std::memcpy(bytes.data() + size - checksum, &f.h, sizeof f.h);
  }
  const std::string path = icedem::fuzz::as_file(
      reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size(), "checkpoint.bin");
  try {
    (void)icedem::load_checkpoint(path, *m.sim);
    m.sim->step();  // a state that loads can be stepped
  } catch (const icedem::CheckpointError&) {
  } catch (const icedem::InputError&) {
  } catch (const icedem::NonFiniteState&) {  // a finite checkpoint whose step is not
  }
  return 0;
}
