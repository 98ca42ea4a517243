// The STL reader, ASCII and binary (parse_stl and read_stl): a mesh or an InputError.
#include <cstddef>
#include <cstdint>

#include "fuzz_input.hpp"
#include "icedem/io/input_error.hpp"
#include "icedem/io/stl.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = icedem::fuzz::as_file(data, size, "mesh.stl");
  try {
    (void)icedem::read_stl(path, 1e-3);
  } catch (const icedem::InputError&) {
  }
  return 0;
}
