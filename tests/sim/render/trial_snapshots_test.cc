#include "sim/render/trial_snapshots.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "datasets/labels.h"
#include "sim/render/frame_state.h"
#include "sim/render/png_writer.h"
#include "tests/sim/render/egl_test_fixture.h"
#include "tests/sim/render/synthetic_dataset.h"

namespace nicobench::render {
namespace {

class TrialSnapshotsTest : public EglTest {
 protected:
  static void SetUpTestSuite() {
    EglTest::SetUpTestSuite();
    dir_ = std::filesystem::temp_directory_path() /
           ("nicobench_trial_snapshots_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    // pick (6 phases), wave (4), place (8).
    testing::WriteSyntheticDataset(dir_ / "tiny.h5", {0, 6, 2});
    dataset_ = std::make_unique<Dataset>(ReadDataset(dir_ / "tiny.h5"));
  }
  static void TearDownTestSuite() {
    dataset_.reset();
    std::filesystem::remove_all(dir_);
    EglTest::TearDownTestSuite();
  }
  static inline std::filesystem::path dir_;
  static inline std::unique_ptr<Dataset> dataset_;
};

TEST_F(TrialSnapshotsTest, ContactSheetHasOnePanelPerPhase) {
  const sim::RobotModel& model = sim::DefaultRobotModel();
  TrialSnapshots snapshots(context(), model, {.width = 96, .height = 72});
  const Camera camera = WorkspaceCamera(model, "side");
  for (std::int64_t t = 0; t < dataset_->header.trial_count(); ++t) {
    const int action = dataset_->header.trials[static_cast<std::size_t>(t)].action;
    const int phase_count = static_cast<int>(PhaseSequence(action).size());
    ASSERT_EQ(static_cast<int>(PhaseStartFrames(TrialPhases(*dataset_, t)).size()), phase_count);
    const Image sheet = snapshots.ContactSheet(*dataset_, t, camera, "side");
    const ContactSheetOptions options{.title = TrialSnapshots::SheetTitle(*dataset_, t, "side")};
    const ContactSheetLayout layout = LayoutContactSheet(phase_count, 96, 72, options);
    EXPECT_EQ(sheet.width, layout.width) << "trial " << t;
    EXPECT_EQ(sheet.height, layout.height) << "trial " << t;
    // Each panel is the render of its phase's first frame, and consecutive phases differ.
    const std::vector<int> starts = PhaseStartFrames(TrialPhases(*dataset_, t));
    Image previous;
    for (int p = 0; p < phase_count; ++p) {
      const Image frame =
          snapshots.RenderFrame(*dataset_, t, starts[static_cast<std::size_t>(p)], camera);
      const PanelRect& r = layout.panels[static_cast<std::size_t>(p)];
      for (int y = 0; y < r.height; y += 7) {
        for (int x = 0; x < r.width; x += 5)
          ASSERT_EQ(sheet.At(r.x + x, r.y + y), frame.At(x, y)) << "panel " << p;
      }
      EXPECT_FALSE(frame == previous) << "phase " << p << " looks like the one before";
      previous = frame;
    }
  }
  EXPECT_NE(TrialSnapshots::SheetTitle(*dataset_, 1, "side").find("wave"), std::string::npos);
}

TEST_F(TrialSnapshotsTest, SameFrameRendersToIdenticalBytes) {
  TrialSnapshots snapshots(context(), sim::DefaultRobotModel(), {.width = 120, .height = 90});
  const Camera camera = WorkspaceCamera(sim::DefaultRobotModel(), "front");
  const std::string first = EncodePng(snapshots.RenderFrame(*dataset_, 0, 5, camera));
  snapshots.RenderFrame(*dataset_, 2, 1, camera);
  EXPECT_EQ(EncodePng(snapshots.RenderFrame(*dataset_, 0, 5, camera)), first);
}

TEST_F(TrialSnapshotsTest, OneSheetPerActionPresent) {
  const auto files =
      WriteActionContactSheets(*dataset_, dir_ / "sheets", "front", {.width = 64, .height = 48});
  ASSERT_EQ(files.size(), 3U);
  EXPECT_EQ(files[0].filename(), "sheet_pick.png");
  EXPECT_EQ(files[1].filename(), "sheet_place.png");
  EXPECT_EQ(files[2].filename(), "sheet_wave.png");
  const Image wave = ReadPng(files[2]);
  const ContactSheetLayout layout = LayoutContactSheet(4, 64, 48, {.title = "x"});
  EXPECT_EQ(wave.width, layout.width);
  EXPECT_EQ(wave.height, layout.height);
}

TEST_F(TrialSnapshotsTest, BadTrialsAndFramesAreInputErrors) {
  EXPECT_EQ(FindTrial(*dataset_, 2, "tiny.h5"), 2);
  try {
    FindTrial(*dataset_, 9, "tiny.h5");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("0..2"), std::string::npos) << e.what();
  }
  TrialSnapshots snapshots(context(), sim::DefaultRobotModel(), {.width = 32, .height = 32});
  const Camera camera = WorkspaceCamera(sim::DefaultRobotModel(), "top");
  EXPECT_THROW(snapshots.RenderFrame(*dataset_, 0, 24, camera), InputError);  // pick: 6 x 4 frames
  EXPECT_THROW(snapshots.RenderFrame(*dataset_, 3, 0, camera), InputError);
  EXPECT_EQ(TrialObject(*dataset_, 0).name, sim::AllObjects()[3].name);
}

}  // namespace
}  // namespace nicobench::render
