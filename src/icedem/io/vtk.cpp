#include "icedem/io/vtk.hpp"

#include "icedem/io/atomic_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cassert>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <type_traits>

namespace icedem {

namespace {

namespace fs = std::filesystem;

constexpr std::string_view b64_alphabet =
    "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

// Encodes n bytes, n a multiple of 3, into 4 n / 3 characters.
void encode_triplets(const unsigned char* in, std::size_t n, char* out) {
  for (std::size_t k = 0; k + 3 <= n; k += 3) {
    const std::uint32_t v = std::uint32_t{in[k]} << 16 | std::uint32_t{in[k + 1]} << 8 | in[k + 2];
    *out++ = b64_alphabet[v >> 18 & 63];
    *out++ = b64_alphabet[v >> 12 & 63];
    *out++ = b64_alphabet[v >> 6 & 63];
    *out++ = b64_alphabet[v & 63];
  }
}

// Encodes the last n = 1 or 2 bytes into 4 characters, padded with '='.
void encode_tail(const unsigned char* in, std::size_t n, char* out) {
  assert(n == 1 || n == 2);
  const std::uint32_t v = std::uint32_t{in[0]} << 16 | (n == 2 ? std::uint32_t{in[1]} << 8 : 0u);
  out[0] = b64_alphabet[v >> 18 & 63];
  out[1] = b64_alphabet[v >> 12 & 63];
  out[2] = n == 2 ? b64_alphabet[v >> 6 & 63] : '=';
  out[3] = '=';
}

// VTK's name of each element type.
template <class T>
constexpr std::string_view vtk_type() {
  if constexpr (std::is_same_v<T, double>) return "Float64";
  if constexpr (std::is_same_v<T, std::int8_t>) return "Int8";
  if constexpr (std::is_same_v<T, std::uint8_t>) return "UInt8";
  if constexpr (std::is_same_v<T, std::int32_t>) return "Int32";
  if constexpr (std::is_same_v<T, std::uint32_t>) return "UInt32";
  if constexpr (std::is_same_v<T, std::int64_t>) return "Int64";
  if constexpr (std::is_same_v<T, std::uint64_t>) return "UInt64";
}

// Values in, base64 of their little-endian bytes out to a stream, one buffer at a time.
class Base64Stream {
 public:
  explicit Base64Stream(std::ostream& out) : out_(out), raw_(3 * 16384), text_(4 * 16384) {}

  template <class T>
  void put(T value) {
    static_assert(std::is_arithmetic_v<T>);
    if (fill_ + sizeof(T) > raw_.size()) encode_whole_triplets();
    unsigned char* p = raw_.data() + fill_;
    std::memcpy(p, &value, sizeof(T));
    if constexpr (std::endian::native == std::endian::big) std::reverse(p, p + sizeof(T));
    fill_ += sizeof(T);
    count_ += sizeof(T);
  }

  // Ends the base64 stream (with its padding); the next put starts a new one.
  void finish() {
    encode_whole_triplets();
    if (fill_ > 0) {
      encode_tail(raw_.data(), fill_, text_.data());
      out_.write(text_.data(), 4);
      fill_ = 0;
    }
  }

  // Bytes put so far.
  [[nodiscard]] std::uint64_t count() const { return count_; }

 private:
  // Writes out the buffer's whole triplets and keeps the 0 to 2 bytes after them.
  void encode_whole_triplets() {
    const std::size_t whole = fill_ - fill_ % 3;
    encode_triplets(raw_.data(), whole, text_.data());
    out_.write(text_.data(), static_cast<std::streamsize>(whole / 3 * 4));
    std::memmove(raw_.data(), raw_.data() + whole, fill_ - whole);
    fill_ -= whole;
  }

  std::ostream& out_;
  std::vector<unsigned char> raw_;  // a multiple of 3 bytes
  std::vector<char> text_;
  std::size_t fill_ = 0;
  std::uint64_t count_ = 0;
};

// One <DataArray> of `tuples` tuples of `components` values of type T, inline binary: produce(b)
// puts every value, in order, with b.put<T>(value).
template <class T, class Produce>
void data_array(std::ostream& out, Base64Stream& b64, std::string_view indent,
                std::string_view name, int components, std::size_t tuples, bool write_tuples,
                Produce&& produce) {
  out << fmt::format("{}<DataArray type=\"{}\" Name=\"{}\"", indent, vtk_type<T>(), name);
  if (components != 1) out << fmt::format(" NumberOfComponents=\"{}\"", components);
  if (write_tuples) out << fmt::format(" NumberOfTuples=\"{}\"", tuples);
  out << fmt::format(" format=\"binary\">\n{}  ", indent);
  const std::uint64_t bytes =
      std::uint64_t{tuples} * static_cast<std::uint64_t>(components) * sizeof(T);
  b64.put<std::uint64_t>(bytes);
  const std::uint64_t start = b64.count();
  produce(b64);
  assert(b64.count() - start == bytes);
  (void)start;
  b64.finish();
  out << fmt::format("\n{}</DataArray>\n", indent);
}

template <class Produce>
void vec3_array(std::ostream& out, Base64Stream& b64, std::string_view indent,
                std::string_view name, std::size_t tuples, Produce&& vec_at) {
  data_array<double>(out, b64, indent, name, 3, tuples, false, [&](Base64Stream& b) {
    for (std::size_t k = 0; k < tuples; ++k) {
      const Vec3 u = vec_at(k);
      b.put(u.x);
      b.put(u.y);
      b.put(u.z);
    }
  });
}

std::string xml_escape(std::string_view s) {
  std::string e;
  e.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&':
        e += "&amp;";
        break;
      case '<':
        e += "&lt;";
        break;
      case '>':
        e += "&gt;";
        break;
      case '"':
        e += "&quot;";
        break;
      case '\'':
        e += "&apos;";
        break;
      default:
        e += c;
    }
  }
  return e;
}

// Throws unless the stores that write_vtp reads agree in their lengths and every bond joins two
// existing particles.
void check_stores(const fs::path& path, const Simulation& sim) {
  const ParticleStore& ps = sim.particles;
  const BondStore& bs = sim.bonds;
  const std::size_t n = ps.size(), nb = bs.size();
  if (ps.v.size() != n || ps.w.size() != n || ps.r.size() != n || ps.x0.size() != n ||
      ps.id.size() != n) {
    throw std::runtime_error(fmt::format(
        "cannot write {}: the particle arrays differ in length (x {}, v {}, w {}, r {}, x0 {}, "
        "id {})",
        path.string(), n, ps.v.size(), ps.w.size(), ps.r.size(), ps.x0.size(), ps.id.size()));
  }
  if (bs.j.size() != nb || bs.state.size() != nb || bs.fn.size() != nb) {
    throw std::runtime_error(fmt::format(
        "cannot write {}: the bond arrays differ in length (i {}, j {}, state {}, fn {})",
        path.string(), nb, bs.j.size(), bs.state.size(), bs.fn.size()));
  }
  for (std::size_t b = 0; b < nb; ++b) {
    if (bs.i[b] >= n || bs.j[b] >= n) {
      throw std::runtime_error(
          fmt::format("cannot write {}: bond {} joins particles {} and {}, but there are {}",
                      path.string(), b, bs.i[b], bs.j[b], n));
    }
  }
}

}  // namespace

std::string base64_encode(std::span<const std::byte> bytes) {
  const auto* in = reinterpret_cast<const unsigned char*>(bytes.data());
  const std::size_t n = bytes.size(), whole = n - n % 3;
  std::string s((n + 2) / 3 * 4, '\0');
  encode_triplets(in, whole, s.data());
  if (whole < n) encode_tail(in + whole, n - whole, s.data() + whole / 3 * 4);
  return s;
}

void write_vtp(const fs::path& path, const Simulation& sim) {
  check_stores(path, sim);
  const ParticleStore& ps = sim.particles;
  const BondStore& bs = sim.bonds;
  const std::size_t n = ps.size(), nb = bs.size(), cells = n + nb;

  std::vector<std::int32_t> broken(n, 0);
  for (std::size_t b = 0; b < nb; ++b) {
    if (bs.state[b] == BondState::broken) {
      ++broken[bs.i[b]];
      ++broken[bs.j[b]];
    }
  }

  write_stream_atomic(path, [&](std::ostream& out) {
    Base64Stream b64(out);
    constexpr std::string_view in4 = "        ";
    out << "<?xml version=\"1.0\"?>\n"
           "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
           "header_type=\"UInt64\">\n"
           "  <PolyData>\n"
           "    <FieldData>\n";
    data_array<double>(out, b64, "      ", "TimeValue", 1, 1, true,
                       [&](Base64Stream& b) { b.put(sim.time()); });
    out << "    </FieldData>\n";
    out << fmt::format(
        "    <Piece NumberOfPoints=\"{}\" NumberOfVerts=\"{}\" NumberOfLines=\"{}\" "
        "NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n",
        n, n, nb);

    out << "      <PointData>\n";
    data_array<std::uint32_t>(out, b64, in4, "id", 1, n, false, [&](Base64Stream& b) {
      for (std::size_t k = 0; k < n; ++k) b.put(ps.id[k]);
    });
    data_array<double>(out, b64, in4, "radius", 1, n, false, [&](Base64Stream& b) {
      for (std::size_t k = 0; k < n; ++k) b.put(ps.r[k]);
    });
    vec3_array(out, b64, in4, "velocity", n, [&](std::size_t k) { return ps.v[k]; });
    vec3_array(out, b64, in4, "angular_velocity", n, [&](std::size_t k) { return ps.w[k]; });
    vec3_array(out, b64, in4, "displacement", n, [&](std::size_t k) { return ps.x[k] - ps.x0[k]; });
    data_array<std::int32_t>(out, b64, in4, "broken_bonds", 1, n, false, [&](Base64Stream& b) {
      for (std::size_t k = 0; k < n; ++k) b.put(broken[k]);
    });
    out << "      </PointData>\n";

    out << "      <CellData>\n";
    data_array<std::uint8_t>(out, b64, in4, "kind", 1, cells, false, [&](Base64Stream& b) {
      for (std::size_t k = 0; k < n; ++k) b.put(std::uint8_t{0});
      for (std::size_t k = 0; k < nb; ++k) b.put(std::uint8_t{1});
    });
    data_array<std::int8_t>(out, b64, in4, "bond_state", 1, cells, false, [&](Base64Stream& b) {
      for (std::size_t k = 0; k < n; ++k) b.put(std::int8_t{-1});
      for (std::size_t k = 0; k < nb; ++k) {
        b.put(std::int8_t{bs.state[k] == BondState::broken ? std::int8_t{1} : std::int8_t{0}});
      }
    });
    data_array<double>(out, b64, in4, "bond_normal_force", 1, cells, false, [&](Base64Stream& b) {
      for (std::size_t k = 0; k < n; ++k) b.put(0.0);
      for (std::size_t k = 0; k < nb; ++k) b.put(bs.state[k] == BondState::intact ? bs.fn[k] : 0.0);
    });
    out << "      </CellData>\n";

    out << "      <Points>\n";
    vec3_array(out, b64, in4, "Points", n, [&](std::size_t k) { return ps.x[k]; });
    out << "      </Points>\n";

    out << "      <Verts>\n";
    data_array<std::int64_t>(out, b64, in4, "connectivity", 1, n, false, [&](Base64Stream& b) {
      for (std::size_t k = 0; k < n; ++k) b.put(static_cast<std::int64_t>(k));
    });
    data_array<std::int64_t>(out, b64, in4, "offsets", 1, n, false, [&](Base64Stream& b) {
      for (std::size_t k = 0; k < n; ++k) b.put(static_cast<std::int64_t>(k + 1));
    });
    out << "      </Verts>\n";

    out << "      <Lines>\n";
    data_array<std::int64_t>(out, b64, in4, "connectivity", 1, 2 * nb, false, [&](Base64Stream& b) {
      for (std::size_t k = 0; k < nb; ++k) {
        b.put(std::int64_t{bs.i[k]});
        b.put(std::int64_t{bs.j[k]});
      }
    });
    data_array<std::int64_t>(out, b64, in4, "offsets", 1, nb, false, [&](Base64Stream& b) {
      for (std::size_t k = 0; k < nb; ++k) b.put(static_cast<std::int64_t>(2 * (k + 1)));
    });
    out << "      </Lines>\n";

    out << "    </Piece>\n"
           "  </PolyData>\n"
           "</VTKFile>\n";
  });
}

void write_pvd(const fs::path& path, const std::vector<PvdEntry>& entries) {
  write_stream_atomic(path, [&](std::ostream& out) {
    out << "<?xml version=\"1.0\"?>\n"
           "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
           "  <Collection>\n";
    for (const PvdEntry& e : entries) {
      // {} is the shortest text that reads back as the same double
      out << fmt::format("    <DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{}\"/>\n",
                         e.time, xml_escape(e.file));
    }
    out << "  </Collection>\n"
           "</VTKFile>\n";
  });
}

}  // namespace icedem
