#include "icedem/build/sheet.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace icedem {

SheetInfo make_sheet(const SheetSpec& spec, ParticleStore& ps) {
  const double d = spec.diameter;
  if (!(d > 0.0) || !(spec.length >= d) || !(spec.width >= d) || !(spec.density > 0.0)) {
    throw std::invalid_argument("sheet needs D > 0, length and width >= D, density > 0");
  }
  const bool hex = spec.packing == Packing::hexagonal;
  const double row_pitch = hex ? d * std::sqrt(3.0) / 2.0 : d;
  SheetInfo info;
  info.first = static_cast<std::uint32_t>(ps.size());
  info.columns = static_cast<int>(std::floor(spec.length / d + 1e-9));
  info.rows = 1 + static_cast<int>(std::floor((spec.width - d) / row_pitch + 1e-9));
  info.layers = std::max(1, static_cast<int>(std::lround(spec.thickness / d)));
  for (int l = 0; l < info.layers; ++l) {
    for (int r = 0; r < info.rows; ++r) {
      const bool shifted = hex && (r % 2 == 1);
      const int cols = shifted ? info.columns - 1 : info.columns;
      for (int c = 0; c < cols; ++c) {
        const Vec3 p = spec.origin + Vec3{(c + (shifted ? 0.5 : 0.0)) * d, r * row_pitch, l * d};
        ps.add(p, 0.5 * d, spec.density);
      }
    }
  }
  info.count = static_cast<std::uint32_t>(ps.size()) - info.first;
  return info;
}

}  // namespace icedem
