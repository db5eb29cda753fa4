// A contact sheet: equally sized panels in a grid, each with a text label beneath it,
// and a title line on top, drawn with Cairo (text in DejaVu Sans / the fontconfig
// "sans-serif" face).
//
//   +---------------------------------------------+
//   | title                                       |
//   | [panel 0]   [panel 1]   [panel 2]  [panel 3] |
//   |  label 0     label 1     label 2    label 3  |
//   | [panel 4]   ...                             |
//   +---------------------------------------------+
#pragma once

#include <string>
#include <vector>

#include "sim/render/image.h"

namespace nicobench::render {

struct ContactSheetPanel {
  Image image;
  std::string label;
};

struct ContactSheetOptions {
  std::string title;
  // Panels per row; 0 picks min(panel count, 4).
  int columns = 0;
  // Spacing around panels, label strip height and title strip height [pixels].
  int margin = 10;
  int label_height = 24;
  int title_height = 34;
  double label_font_size = 15.0;
  double title_font_size = 19.0;
};

// Where each panel image lands on the sheet (top-left corner and size, pixels).
struct PanelRect {
  int x = 0;
  int y = 0;
  int width = 0;
  int height = 0;
};

struct ContactSheetLayout {
  int width = 0;
  int height = 0;
  int columns = 0;
  int rows = 0;
  // One rect per panel, in panel order (row-major).
  std::vector<PanelRect> panels;
};

// The grid for `panel_count` panels of panel_width x panel_height.
// @throws InputError if panel_count < 1, a panel size < 1, or options are negative.
ContactSheetLayout LayoutContactSheet(int panel_count, int panel_width, int panel_height,
                                      const ContactSheetOptions& options);

// Composes the sheet: white background, panels at LayoutContactSheet's rects, labels
// centred beneath, title top left.
// @throws InputError if there are no panels or the panels differ in size.
Image ComposeContactSheet(const std::vector<ContactSheetPanel>& panels,
                          const ContactSheetOptions& options);

}  // namespace nicobench::render
