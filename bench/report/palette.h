// Colours of the figures: a categorical palette of 27 distinct colours (one per phase
// label), a 6-colour grasp palette, the colour of dead neurons, and a sequential colour
// map for continuous values (U-matrix, colour bars).
#pragma once

#include <cstdint>
#include <vector>

namespace nicobench::report {

// An opaque colour, components in [0, 1].
struct Rgb {
  double r = 0.0;
  double g = 0.0;
  double b = 0.0;

  // From 0xRRGGBB.
  static Rgb FromHex(std::uint32_t hex);
  // The 8-bit components as 0xRRGGBB (rounded), as a PNG pixel stores them.
  std::uint32_t ToHex() const;
  friend bool operator==(const Rgb&, const Rgb&) = default;
};

// Which categorical palette labels are drawn with.
enum class PaletteKind {
  kPhase,  // 27 colours, one per phase label (vocabulary order)
  kGrasp,  // 6 colours: power, precision, push, tap, point, wave
};

// The 27 phase colours: pairwise distinct, none grey (grey means a dead neuron).
const std::vector<Rgb>& PhasePalette();
// The 6 grasp colours.
const std::vector<Rgb>& GraspPalette();
const std::vector<Rgb>& Palette(PaletteKind kind);

// Colour of label `label` in `kind`. @throws InputError if label is outside the palette.
Rgb LabelColor(PaletteKind kind, int label);

// The i-th colour of a sequence of unrelated categories (clusters, chart series): the
// strong half of the phase palette first, so neighbours in the sequence contrast.
Rgb DistinctColor(int i);

// Dead neurons (no sample mapped) and missing values.
Rgb DeadColor();
Rgb DeadMarkColor();

// Linear blend: t = 0 gives a, t = 1 gives b.
Rgb Mix(const Rgb& a, const Rgb& b, double t);

// Sequential colour map (viridis-like, dark blue -> green -> yellow), t clamped to [0, 1].
Rgb Sequential(double t);

}  // namespace nicobench::report
