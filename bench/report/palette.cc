#include "bench/report/palette.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/common/check.h"

namespace nicobench::report {

Rgb Rgb::FromHex(std::uint32_t hex) {
  return {((hex >> 16) & 0xff) / 255.0, ((hex >> 8) & 0xff) / 255.0, (hex & 0xff) / 255.0};
}

std::uint32_t Rgb::ToHex() const {
  auto byte = [](double v) {
    return static_cast<std::uint32_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0));
  };
  return (byte(r) << 16) | (byte(g) << 8) | byte(b);
}

const std::vector<Rgb>& PhasePalette() {
  // Tableau 20 without its two greys, plus 9 strong colours far from all of them.
  static const std::vector<Rgb> palette = [] {
    const std::array<std::uint32_t, 27> hex = {
        0x1f77b4, 0xaec7e8, 0xff7f0e, 0xffbb78, 0x2ca02c, 0x98df8a, 0xd62728, 0xff9896, 0x9467bd,
        0xc5b0d5, 0x8c564b, 0xc49c94, 0xe377c2, 0xf7b6d2, 0xbcbd22, 0xdbdb8d, 0x17becf, 0xff4500,
        0x000080, 0x808000, 0xff00ff, 0x00ff7f, 0x800000, 0x2f4f4f, 0xffd700, 0x4b0082, 0x00ced1};
    std::vector<Rgb> colors;
    for (std::uint32_t h : hex) colors.push_back(Rgb::FromHex(h));
    return colors;
  }();
  return palette;
}

const std::vector<Rgb>& GraspPalette() {
  static const std::vector<Rgb> palette = {
      Rgb::FromHex(0x1f77b4),  // power
      Rgb::FromHex(0xff7f0e),  // precision
      Rgb::FromHex(0x2ca02c),  // push
      Rgb::FromHex(0xd62728),  // tap
      Rgb::FromHex(0x9467bd),  // point
      Rgb::FromHex(0x8c564b),  // wave
  };
  return palette;
}

const std::vector<Rgb>& Palette(PaletteKind kind) {
  return kind == PaletteKind::kPhase ? PhasePalette() : GraspPalette();
}

Rgb LabelColor(PaletteKind kind, int label) {
  const std::vector<Rgb>& palette = Palette(kind);
  NB_THROW_UNLESS(label >= 0 && label < static_cast<int>(palette.size()),
                  "label: expected 0.." << palette.size() - 1 << ", got " << label);
  return palette[label];
}

Rgb DistinctColor(int i) {
  const std::vector<Rgb>& palette = PhasePalette();
  const int n = static_cast<int>(palette.size());
  i = ((i % n) + n) % n;
  constexpr int kStrong = 9;  // indices 0, 2, ..., 16 are Tableau's saturated colours
  if (i < kStrong) return palette[2 * i];
  if (i < kStrong + 9) return palette[18 + (i - kStrong)];
  return palette[2 * (i - kStrong - 9) + 1];
}

Rgb DeadColor() { return Rgb::FromHex(0xdcdcdc); }
Rgb DeadMarkColor() { return Rgb::FromHex(0x8a8a8a); }

Rgb Mix(const Rgb& a, const Rgb& b, double t) {
  return {a.r + (b.r - a.r) * t, a.g + (b.g - a.g) * t, a.b + (b.b - a.b) * t};
}

Rgb Sequential(double t) {
  // Control points sampled from matplotlib's viridis at t = 0, 0.125, ..., 1.
  static const std::array<std::uint32_t, 9> stops = {
      0x440154, 0x472c7a, 0x3b518b, 0x2c718e, 0x21908d, 0x27ad81, 0x5cc863, 0xaadc32, 0xfde725};
  if (!(t >= 0.0)) t = 0.0;  // also catches NaN
  t = std::min(t, 1.0);
  const double position = t * (stops.size() - 1);
  const std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(position), stops.size() - 2);
  return Mix(Rgb::FromHex(stops[i]), Rgb::FromHex(stops[i + 1]), position - i);
}

}  // namespace nicobench::report
