#include "icedem/io/stl.hpp"

#include <array>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string_view>
#include <system_error>

#include "icedem/io/input_error.hpp"

namespace icedem {

namespace {

using Triangle = TriangleMesh::Triangle;

constexpr std::size_t header_bytes = 84;  // 80-byte free text, then the uint32 triangle count
constexpr std::size_t facet_bytes = 50;   // normal, three vertices (12 floats), uint16 attribute

std::string read_all(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (st.type() == fs::file_type::not_found) throw InputError(path, 0, "", "file not found");
  if (ec) throw InputError(path, 0, "", "cannot access file: " + ec.message());
  if (fs::is_directory(st)) throw InputError(path, 0, "", "is a directory, not an STL file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", "cannot open file for reading");
  std::string data;
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size >= 0) {
    in.seekg(0, std::ios::beg);
    data.resize(static_cast<std::size_t>(size));
    in.read(data.data(), size);
    if (in.gcount() != size) throw InputError(path, 0, "", "read error");
  } else {  // not seekable (a pipe): read it as it comes
    in.clear();
    data.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    if (in.bad()) throw InputError(path, 0, "", "read error");
  }
  return data;
}

// Byte by byte, so the reader does not depend on the host's byte order.
std::uint32_t le32(const char* p) {
  std::array<unsigned char, 4> b{};
  std::memcpy(b.data(), p, 4);
  return std::uint32_t{b[0]} | std::uint32_t{b[1]} << 8 | std::uint32_t{b[2]} << 16 |
         std::uint32_t{b[3]} << 24;
}

std::vector<Triangle> parse_binary(const std::string& path, const std::string& data) {
  const std::uint64_t count = le32(data.data() + 80);
  const std::uint64_t need = header_bytes + facet_bytes * count;
  const std::string declared = "the header declares " + std::to_string(count) + " triangles (" +
                               std::to_string(need) + " bytes) but the file has " +
                               std::to_string(data.size()) + " bytes";
  if (data.size() < need) throw InputError(path, 0, "", "truncated binary STL: " + declared);
  if (data.size() > need) throw InputError(path, 0, "", "binary STL with extra data: " + declared);
  if (count == 0) throw InputError(path, 0, "", "no triangles: the binary header declares 0");
  std::vector<Triangle> tris;
  tris.reserve(count);
  for (std::uint64_t k = 0; k < count; ++k) {
    const char* f = data.data() + header_bytes + facet_bytes * k + 12;  // past the normal
    std::array<Vec3, 3> v;
    for (int i = 0; i < 3; ++i) {
      for (int ax = 0; ax < 3; ++ax) {
        const float x = std::bit_cast<float>(le32(f + 12 * i + 4 * ax));
        if (!std::isfinite(x)) {
          throw InputError(path, 0, "",
                           "triangle " + std::to_string(k) + " has a non-finite coordinate");
        }
        v[i][ax] = static_cast<double>(x);
      }
    }
    const Triangle t{v[0], v[1], v[2]};
    if (TriangleMesh::degenerate(t)) {
      throw InputError(path, 0, "", "degenerate triangle " + std::to_string(k) + " (zero area)");
    }
    tris.push_back(t);
  }
  return tris;
}

bool is_space(char ch) { return std::isspace(static_cast<unsigned char>(ch)) != 0; }

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) !=
        std::tolower(static_cast<unsigned char>(b[i]))) {
      return false;
    }
  }
  return true;
}

// A token for an error message: bounded and printable, whatever the file holds.
std::string quoted(std::string_view t) {
  std::string s = "'";
  for (std::size_t i = 0; i < t.size() && i < 40; ++i) {
    s += std::isprint(static_cast<unsigned char>(t[i])) ? t[i] : '?';
  }
  return s + (t.size() > 40 ? "...'" : "'");
}

// Whitespace-separated tokens with the line each starts on; at the end of the input tok_line stays
// on the last token, which is where a truncated file is best reported.
struct Lexer {
  std::string_view s;
  std::size_t pos = 0;
  int line = 1;
  int tok_line = 1;

  std::string_view next() {
    while (pos < s.size() && is_space(s[pos])) {
      if (s[pos] == '\n') ++line;
      ++pos;
    }
    if (pos < s.size()) tok_line = line;
    const std::size_t start = pos;
    while (pos < s.size() && !is_space(s[pos])) ++pos;
    return s.substr(start, pos - start);
  }
  // The free-text name after "solid" and "endsolid" runs to the end of the line.
  void skip_rest_of_line() {
    while (pos < s.size() && s[pos] != '\n') ++pos;
  }
};

enum class Number { ok, not_a_number, out_of_range };

// from_chars: exact, locale-independent and allocation-free; it does not take a leading '+',
// which some exporters write.
Number to_double(std::string_view t, double& v) {
  if (t.size() > 1 && t[0] == '+' && t[1] != '-' && t[1] != '+') t.remove_prefix(1);
  const char* last = t.data() + t.size();
  const auto [ptr, ec] = std::from_chars(t.data(), last, v);
  if (ec == std::errc::result_out_of_range && ptr == last) return Number::out_of_range;
  return ec == std::errc() && ptr == last && !t.empty() ? Number::ok : Number::not_a_number;
}

// Names a number's place in a facet for messages; vertex 0 is the stored normal.
std::string what_number(int vertex, int axis) {
  const std::string ax(1, "xyz"[axis]);
  return vertex == 0 ? ax + " component of the normal"
                     : ax + " coordinate of vertex " + std::to_string(vertex);
}

std::vector<Triangle> parse_ascii(const std::string& path, const std::string& data) {
  Lexer lx{data};
  auto unexpected = [&](std::string_view t, const std::string& expected) {
    return InputError(
        path, lx.tok_line, "",
        (t.empty() ? std::string("unexpected end of file") : "unexpected token " + quoted(t)) +
            ", expected " + expected);
  };
  auto expect = [&](std::string_view keyword) {
    const std::string_view t = lx.next();
    if (!iequals(t, keyword)) throw unexpected(t, "'" + std::string(keyword) + "'");
  };
  // The normal may be non-finite (some exporters write nan for slivers): it is ignored anyway.
  auto number = [&](int vertex, int axis) {
    const std::string_view t = lx.next();
    double v = 0.0;
    const Number got = to_double(t, v);
    if (got == Number::not_a_number) {
      throw unexpected(t, "a number for the " + what_number(vertex, axis));
    }
    if (vertex > 0 && got == Number::out_of_range) {
      throw InputError(
          path, lx.tok_line, "",
          what_number(vertex, axis) + " " + quoted(t) + " is out of the range of double");
    }
    if (vertex > 0 && !std::isfinite(v)) {
      throw InputError(path, lx.tok_line, "",
                       "non-finite " + what_number(vertex, axis) + " " + quoted(t));
    }
    return v;
  };

  std::vector<Triangle> tris;
  std::string_view t = lx.next();
  if (!iequals(t, "solid")) throw unexpected(t, "'solid' at the start of an ASCII STL file");
  for (;;) {  // one "solid ... endsolid" block
    lx.skip_rest_of_line();
    for (;;) {
      t = lx.next();
      if (iequals(t, "endsolid")) break;
      if (!iequals(t, "facet")) throw unexpected(t, "'facet' or 'endsolid'");
      const int facet_line = lx.tok_line;
      expect("normal");
      for (int ax = 0; ax < 3; ++ax) number(0, ax);
      expect("outer");
      expect("loop");
      std::array<Vec3, 3> v;
      for (int i = 0; i < 3; ++i) {
        expect("vertex");
        for (int ax = 0; ax < 3; ++ax) {
          v[i][ax] = number(i + 1, ax);
        }
      }
      expect("endloop");
      expect("endfacet");
      const Triangle tri{v[0], v[1], v[2]};
      if (TriangleMesh::degenerate(tri)) {
        throw InputError(path, facet_line, "",
                         "degenerate triangle " + std::to_string(tris.size()) + " (zero area)");
      }
      tris.push_back(tri);
    }
    lx.skip_rest_of_line();
    t = lx.next();
    if (t.empty()) break;
    if (!iequals(t, "solid")) throw unexpected(t, "'solid' or the end of the file");
  }
  if (tris.empty()) throw InputError(path, 0, "", "no triangles: the file has no facets");
  return tris;
}

std::string shortest(double x) {
  std::array<char, 32> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), x);
  return std::string(buf.data(), res.ptr);
}

}  // namespace

std::vector<Triangle> parse_stl(const std::string& path) {
  const std::string data = read_all(path);
  if (data.empty()) throw InputError(path, 0, "", "empty file");
  if (data.size() >= header_bytes) {
    const std::uint64_t count = le32(data.data() + 80);
    if (data.size() == header_bytes + facet_bytes * count) return parse_binary(path, data);
  }
  // Binary STL holds zero bytes (the attribute words, any coordinate 0), text never does: a text
  // file that is no STL gets the ASCII parser's precise complaint, not a size mismatch.
  if (data.find('\0') == std::string::npos) return parse_ascii(path, data);
  if (data.size() >= header_bytes) return parse_binary(path, data);  // reports the size mismatch
  throw InputError(path, 0, "",
                   "not an STL file: binary data shorter than the 84-byte header (" +
                       std::to_string(data.size()) + " bytes)");
}

TriangleMesh read_stl(const std::string& path, double scale) {
  if (!std::isfinite(scale) || !(scale > 0.0)) {
    throw InputError(path, 0, "", "mesh scale must be finite and positive, got " + shortest(scale));
  }
  std::vector<Triangle> tris = parse_stl(path);
  if (scale != 1.0) {
    for (Triangle& t : tris) {
      t.a *= scale;
      t.b *= scale;
      t.c *= scale;
    }
  }
  try {
    return TriangleMesh(std::move(tris));
  } catch (const std::invalid_argument& e) {  // a triangle scaled into underflow or overflow
    throw InputError(path, 0, "", std::string(e.what()) + " after scaling by " + shortest(scale));
  }
}

}  // namespace icedem
