#include "sim/render/contact_sheet.h"

#include <gtest/gtest.h>

#include "core/common/check.h"

namespace nicobench::render {
namespace {

TEST(ContactSheetTest, LayoutHasOnePanelRectPerPanelWithoutOverlap) {
  const ContactSheetOptions options{.title = "pick"};
  for (int count : {1, 4, 6, 8}) {
    const ContactSheetLayout layout = LayoutContactSheet(count, 160, 120, options);
    ASSERT_EQ(static_cast<int>(layout.panels.size()), count);
    EXPECT_EQ(layout.columns, std::min(count, 4));
    EXPECT_EQ(layout.rows, (count + 3) / 4);
    for (int i = 0; i < count; ++i) {
      const PanelRect& a = layout.panels[i];
      EXPECT_GE(a.x, 0);
      EXPECT_LE(a.x + a.width, layout.width);
      EXPECT_LE(a.y + a.height + options.label_height, layout.height);
      for (int j = i + 1; j < count; ++j) {
        const PanelRect& b = layout.panels[j];
        const bool apart = a.x + a.width <= b.x || b.x + b.width <= a.x || a.y + a.height <= b.y ||
                           b.y + b.height <= a.y;
        EXPECT_TRUE(apart) << i << " overlaps " << j;
      }
    }
  }
}

TEST(ContactSheetTest, EachPanelsPixelsLandInItsRectAndLabelsAreDrawn) {
  std::vector<ContactSheetPanel> panels;
  for (int i = 0; i < 6; ++i) {
    const auto v = static_cast<std::uint8_t>(40 * i);
    panels.push_back({Image(50, 30, {v, static_cast<std::uint8_t>(255 - v), 128}),
                      "phase " + std::to_string(i)});
  }
  const ContactSheetOptions options{.title = "a title", .columns = 3};
  const Image sheet = ComposeContactSheet(panels, options);
  const ContactSheetLayout layout = LayoutContactSheet(6, 50, 30, options);
  ASSERT_EQ(sheet.width, layout.width);
  ASSERT_EQ(sheet.height, layout.height);
  for (int i = 0; i < 6; ++i) {
    const PanelRect& r = layout.panels[i];
    EXPECT_EQ(sheet.At(r.x + 25, r.y + 15), panels[i].image.At(0, 0)) << "panel " << i;
    EXPECT_EQ(sheet.At(r.x, r.y), panels[i].image.At(0, 0));
    EXPECT_EQ(sheet.At(r.x + r.width - 1, r.y + r.height - 1), panels[i].image.At(0, 0));
    // Some dark label pixels in the strip beneath the panel.
    int dark = 0;
    for (int y = r.y + r.height; y < r.y + r.height + options.label_height; ++y) {
      for (int x = r.x; x < r.x + r.width; ++x) dark += sheet.At(x, y)[0] < 100 ? 1 : 0;
    }
    EXPECT_GT(dark, 10) << "label of panel " << i;
  }
}

TEST(ContactSheetTest, RejectsNoPanelsAndMixedSizes) {
  EXPECT_THROW(ComposeContactSheet({}, {}), InputError);
  EXPECT_THROW(ComposeContactSheet({{Image(10, 10), "a"}, {Image(10, 11), "b"}}, {}), InputError);
  EXPECT_THROW(LayoutContactSheet(0, 10, 10, {}), InputError);
}

}  // namespace
}  // namespace nicobench::render
