#include "core/windowing/windowing.h"

#include <gtest/gtest.h>

#include <map>
#include <set>
#include <vector>

#include "core/common/check.h"

namespace nicobench::windowing {
namespace {

TEST(WindowingTest, WindowsPerTrialCounts) {
  const WindowParams p;  // W = 30, S = 15
  EXPECT_EQ(WindowsPerTrial(0, p), 0);
  EXPECT_EQ(WindowsPerTrial(29, p), 0);
  EXPECT_EQ(WindowsPerTrial(30, p), 1);
  EXPECT_EQ(WindowsPerTrial(44, p), 1);
  EXPECT_EQ(WindowsPerTrial(45, p), 2);
  EXPECT_EQ(WindowsPerTrial(306, p), 19);                 // (306 - 30) / 15 + 1
  EXPECT_EQ(WindowsPerTrial(10, WindowParams{4, 3}), 3);  // starts 0, 3, 6
  EXPECT_THROW(WindowsPerTrial(10, WindowParams{0, 1}), InputError);
  EXPECT_THROW(WindowsPerTrial(10, WindowParams{5, 0}), InputError);
  EXPECT_THROW(WindowsPerTrial(-1, p), InputError);
}

// Synthetic recording: trials of known lengths back to back. Row 0 holds the frame's
// index within its trial, row 1 its trial index, row 2 the global frame index squared
// (not linear, so a wrong window position changes its mean), row 3 a constant 7.
// Phase label = frame within trial, action = 10 * trial + frame % 3 (changes every frame,
// so only the exact central frame gives the expected label), grasp = trial.
struct Recording {
  MatrixXf frames;
  std::vector<std::int64_t> start, length;
  std::vector<std::int32_t> phase, action, grasp;
  TrialSpans spans() const { return {start, length}; }
  FrameLabels labels() const { return {phase, action, grasp}; }
};

Recording MakeRecording(const std::vector<std::int64_t>& lengths) {
  Recording r;
  std::int64_t total = 0;
  for (std::int64_t l : lengths) {
    r.start.push_back(total);
    r.length.push_back(l);
    total += l;
  }
  r.frames.resize(4, total);
  for (std::size_t t = 0; t < lengths.size(); ++t) {
    for (std::int64_t f = 0; f < lengths[t]; ++f) {
      const std::int64_t g = r.start[t] + f;
      r.frames(0, g) = static_cast<float>(f);
      r.frames(1, g) = static_cast<float>(t);
      r.frames(2, g) = static_cast<float>(g * g);
      r.frames(3, g) = 7.0f;
      r.phase.push_back(static_cast<std::int32_t>(f));
      r.action.push_back(static_cast<std::int32_t>(10 * t + f % 3));
      r.grasp.push_back(static_cast<std::int32_t>(t));
    }
  }
  return r;
}

TEST(WindowingTest, CountsStartsMeansAndCentralLabelsAreExact) {
  // 30 -> 1 window, 61 -> 3 (starts 0, 15, 30), 10 -> none, 100 -> 5 (0..60).
  const Recording r = MakeRecording({30, 61, 10, 100});
  const std::vector<int> rows = {2, 0, 3};  // any order, any subset
  const Windows w =
      MakeWindows(r.frames, rows, r.spans(), r.labels(), WindowParams{}, Parallelism(1));
  ASSERT_EQ(w.size(), 9);
  EXPECT_EQ(w.features.rows(), 3);
  EXPECT_EQ(w.width, 30);
  EXPECT_EQ(w.stride, 15);
  EXPECT_EQ(w.trial, (std::vector<std::int32_t>{0, 1, 1, 1, 3, 3, 3, 3, 3}));
  EXPECT_EQ(w.start, (std::vector<std::int32_t>{0, 0, 15, 30, 0, 15, 30, 45, 60}));
  for (Eigen::Index k = 0; k < w.size(); ++k) {
    const int t = w.trial[k], s = w.start[k];
    const std::int64_t g0 = r.start[t] + s;
    double sum_sq = 0;
    for (std::int64_t g = g0; g < g0 + 30; ++g) sum_sq += static_cast<double>(g * g);
    EXPECT_FLOAT_EQ(w.features(0, k), static_cast<float>(sum_sq / 30)) << k;
    EXPECT_FLOAT_EQ(w.features(1, k), s + 14.5f) << k;  // mean of s .. s + 29
    EXPECT_EQ(w.features(2, k), 7.0f) << k;
    EXPECT_EQ(w.phase[k], s + 15) << k;  // central frame = start + W/2
    EXPECT_EQ(w.action[k], 10 * t + (s + 15) % 3) << k;
    EXPECT_EQ(w.grasp[k], t) << k;
  }
}

TEST(WindowingTest, OtherWidthAndStride) {
  const Recording r = MakeRecording({10, 7});
  const Windows w = MakeWindows(r.frames, std::vector<int>{0}, r.spans(), r.labels(),
                                WindowParams{4, 3}, Parallelism(1));
  // 10 frames: starts 0, 3, 6; 7 frames: starts 0, 3.
  EXPECT_EQ(w.start, (std::vector<std::int32_t>{0, 3, 6, 0, 3}));
  EXPECT_EQ(w.phase, (std::vector<std::int32_t>{2, 5, 8, 2, 5}));  // start + 4/2
  EXPECT_FLOAT_EQ(w.features(0, 2), 7.5f);                         // mean of 6..9
}

TEST(WindowingTest, SameWindowsOnOneAndTwoThreads) {
  std::vector<std::int64_t> lengths;
  for (int t = 0; t < 300; ++t) lengths.push_back(20 + (t * 37) % 300);
  const Recording r = MakeRecording(lengths);
  const std::vector<int> rows = {0, 1, 2};
  const Windows one = MakeWindows(r.frames, rows, r.spans(), r.labels(), {}, Parallelism(1));
  const Windows two = MakeWindows(r.frames, rows, r.spans(), r.labels(), {}, Parallelism(2));
  EXPECT_EQ(one.features, two.features);
  EXPECT_EQ(one.trial, two.trial);
  EXPECT_EQ(one.start, two.start);
  EXPECT_EQ(one.phase, two.phase);
}

TEST(WindowingTest, RejectsBadInput) {
  const Recording r = MakeRecording({40, 40});
  const std::vector<int> rows = {0};
  EXPECT_THROW(
      MakeWindows(r.frames, std::vector<int>{4}, r.spans(), r.labels(), {}, Parallelism(1)),
      InputError);
  const std::vector<std::int64_t> bad_start = {0, 50};
  EXPECT_THROW(
      MakeWindows(r.frames, rows, TrialSpans{bad_start, r.length}, r.labels(), {}, Parallelism(1)),
      InputError);
  const std::vector<std::int64_t> one_length = {40};
  EXPECT_THROW(
      MakeWindows(r.frames, rows, TrialSpans{r.start, one_length}, r.labels(), {}, Parallelism(1)),
      InputError);
  const std::vector<std::int32_t> short_phase(79, 0);
  try {
    MakeWindows(r.frames, rows, r.spans(), FrameLabels{short_phase, r.action, r.grasp}, {},
                Parallelism(1));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("phase labels: expected one per frame (80), got 79"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(
      MakeWindows(r.frames, rows, r.spans(), r.labels(), WindowParams{0, 15}, Parallelism(1)),
      InputError);
}

TEST(StratificationTest, EveryActionKeepsTheSmallestCount) {
  // Action 0: 10 windows, 1: 4, 2: none, 3: 7, interleaved.
  std::vector<std::int32_t> action;
  for (int i = 0; i < 10; ++i) action.push_back(0);
  for (int i = 0; i < 7; ++i) action.push_back(3);
  for (int i = 0; i < 4; ++i) action.push_back(1);
  std::swap(action[2], action[18]);
  const std::vector<Eigen::Index> kept = StratifyByAction(action, 99);
  ASSERT_EQ(kept.size(), 12u);
  std::map<int, int> per_action;
  for (std::size_t k = 0; k < kept.size(); ++k) {
    if (k > 0) {
      EXPECT_LT(kept[k - 1], kept[k]);  // ascending, no duplicates
    }
    ++per_action[action[kept[k]]];
  }
  EXPECT_EQ(per_action, (std::map<int, int>{{0, 4}, {1, 4}, {3, 4}}));
  // The smallest action keeps all its windows.
  for (std::size_t w = 0; w < action.size(); ++w) {
    if (action[w] == 1) {
      EXPECT_TRUE(std::find(kept.begin(), kept.end(), static_cast<Eigen::Index>(w)) != kept.end());
    }
  }
}

TEST(StratificationTest, SeededAndDeterministic) {
  std::vector<std::int32_t> action;
  for (int i = 0; i < 1000; ++i) action.push_back(i % 7 == 6 ? 6 : i % 3);
  EXPECT_EQ(StratifyByAction(action, 5), StratifyByAction(action, 5));
  EXPECT_NE(StratifyByAction(action, 5), StratifyByAction(action, 6));
  EXPECT_EQ(StratifyByAction(action, 5).size(), 4u * 142u);  // action 6 has 142 windows
  EXPECT_TRUE(StratifyByAction({}, 1).empty());
  EXPECT_THROW(StratifyByAction(std::vector<std::int32_t>{0, -1}, 1), InputError);
}

TEST(StratificationTest, SelectWindowsKeepsEveryField) {
  const Recording r = MakeRecording({60, 45});
  const Windows w =
      MakeWindows(r.frames, std::vector<int>{0, 1}, r.spans(), r.labels(), {}, Parallelism(1));
  ASSERT_EQ(w.size(), 5);
  const std::vector<Eigen::Index> pick = {4, 1};
  const Windows s = SelectWindows(w, pick);
  ASSERT_EQ(s.size(), 2);
  EXPECT_EQ(s.features.col(0), w.features.col(4));
  EXPECT_EQ(s.features.col(1), w.features.col(1));
  EXPECT_EQ(s.trial, (std::vector<std::int32_t>{w.trial[4], w.trial[1]}));
  EXPECT_EQ(s.start, (std::vector<std::int32_t>{w.start[4], w.start[1]}));
  EXPECT_EQ(s.phase, (std::vector<std::int32_t>{w.phase[4], w.phase[1]}));
  EXPECT_EQ(s.action, (std::vector<std::int32_t>{w.action[4], w.action[1]}));
  EXPECT_EQ(s.grasp, (std::vector<std::int32_t>{w.grasp[4], w.grasp[1]}));
  EXPECT_EQ(s.width, 30);
  const std::vector<Eigen::Index> bad = {5};
  EXPECT_THROW(SelectWindows(w, bad), InputError);
}

}  // namespace
}  // namespace nicobench::windowing
