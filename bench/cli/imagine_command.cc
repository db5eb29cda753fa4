// nicobench imagine --dataset FILE --som DIR --trial K --out DIR [--grid FILE] [--run R5]
//                   [--context ctx-all] [--prefix P] [--panels 8] [--threads T]
// Closed-loop imagination of one test trial (core/esn/imagination.h) with the prediction
// readout trained as `nicobench predict` trains it, decoded into robot motion by retrieval:
// for each imagined step the training step whose z-scored arm + hand features are nearest
// to the imagined BMU weight vectors, and the logged arm and finger joint angles of that
// frame, smoothed with a centred 3-step moving average. Writes DIR/imagine_sheet.png (one
// row real, one row imagined, at the same steps, EGL), DIR/imagine_timeline.png (true,
// recognised, imagined and Markov phases) and DIR/imagine.json.
#include <chrono>
#include <filesystem>
#include <iostream>
#include <limits>

#include "bench/cli/esn_inputs_loader.h"
#include "bench/cli/subcommand.h"
#include "bench/pipeline/esn_grid.h"
#include "bench/pipeline/prediction_stage.h"
#include "bench/report/figures_timeline.h"
#include "core/common/build_info.h"
#include "core/common/check.h"
#include "core/common/output_file.h"
#include "core/common/parallelism.h"
#include "core/esn/imagination.h"
#include "datasets/dataset_io.h"
#include "datasets/schema.h"
#include "sim/model/robot_model.h"
#include "sim/render/camera.h"
#include "sim/render/contact_sheet.h"
#include "sim/render/egl_context.h"
#include "sim/render/frame_state.h"
#include "sim/render/png_writer.h"
#include "sim/render/robot_scene.h"
#include "sim/render/trial_snapshots.h"

namespace nicobench::cli {
namespace {

constexpr int kAngleColumns = kArmJointCount + 13;  // arm joints, then the 13 finger joints

struct ImagineOptions {
  std::string dataset, som_dir, out_dir;
  std::string grid = "bench/configs/esn_grid.json";
  std::string run = "R5";
  std::string context = "ctx-all";
  std::int64_t trial = -1;
  int prefix = 10;
  int panels = 8;
  int threads = 0;
};

// The logged joint angles of one dataset frame [kAngleColumns].
VectorXf FrameAngles(const Dataset& dataset, std::int64_t row) {
  VectorXf q(kAngleColumns);
  for (int j = 0; j < kArmJointCount; ++j) q[j] = dataset.frames(row, col::kArmJointAnglesBegin + j);
  for (int j = 0; j < 13; ++j) q[kArmJointCount + j] = dataset.frames(row, col::kFingerAngles + j);
  return q;
}

void Run(const ImagineOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const Parallelism parallelism(o.threads);
  const pipeline::EsnGrid grid = pipeline::LoadEsnGrid(o.grid);
  const esn::Context context = esn::ParseContext(o.context, "--context");
  const pipeline::EsnRunSpec& spec = pipeline::FindEsnRun(grid, o.run);
  NB_THROW_UNLESS(std::filesystem::is_regular_file(o.dataset),
                  "--dataset: expected an existing dataset file, got '" << o.dataset << "'");
  std::cerr << "imagine: reading " << o.dataset << "\n";
  const Dataset dataset = ReadDataset(o.dataset);
  const std::int64_t position = render::FindTrial(dataset, o.trial, o.dataset);
  const std::filesystem::path som_path = std::filesystem::path(o.som_dir) / "som.h5";
  esn::MapWidths widths;
  const pipeline::EsnInputs inputs = LoadEsnInputs(dataset, som_path, grid.stride, &widths);

  std::vector<int> actions;
  for (const esn::RawTrialSteps& t : inputs.trials) actions.push_back(t.action);
  const esn::TrialSplit split = esn::StratifiedSplit(actions, grid.train_fraction, grid.seed);
  NB_THROW_UNLESS(std::binary_search(split.test.begin(), split.test.end(), position),
                  "--trial: expected a test trial of the grid's split, got " << o.trial
                                                                             << " (a training trial)");
  const esn::InputEncoder encoder(inputs.arm, inputs.hand,
                                  esn::FitDistanceNormaliser(inputs.trials, split.train));
  const pipeline::EncodedTrials encoded =
      pipeline::EncodeTrials(inputs.trials, encoder, {context}, parallelism);
  pipeline::PredictionOptions options;
  const pipeline::PredictionBaselines baselines = pipeline::BuildPredictionBaselines(
      encoded, split.train, inputs.arm.neurons(), inputs.hand.neurons(), options.horizon);
  const MatrixXf w_res = esn::MakeReservoirMatrix(spec.reservoir).cast<float>();
  const pipeline::TrainedPrediction trained = pipeline::TrainPrediction(
      spec, context, w_res, encoder, encoded, split.train, grid, options, parallelism);

  const esn::EncodedTrial& e = encoded.trials[position];
  const MatrixXf& u = encoded.inputs[static_cast<int>(context)][position];
  const int prefix = grid.warmup_steps + o.prefix;
  const esn::Imagination im =
      esn::Imagine(trained.reservoir, trained.predictor, baselines.phases, baselines.arm_chain,
                   baselines.hand_chain, u, e.arm_bmu, e.hand_bmu, e.phase, prefix);
  esn::LockstepOptions lockstep;
  lockstep.warmup_steps = grid.warmup_steps;
  const esn::SequenceRef seq{&u, &e.phase};
  const std::vector<int> recognised = esn::PredictLockstep(
      trained.reservoir, trained.phase_readout, std::span(&seq, 1), lockstep, parallelism)[0];
  const int imagined = static_cast<int>(im.esn.phase.size());

  // Retrieval: the nearest training step (z-scored features) to each imagined BMU pair.
  const int da = inputs.arm.dims(), dh = inputs.hand.dims();
  std::vector<VectorXf> angles(imagined);
  std::vector<std::pair<int, int>> retrieved(imagined);  // (trial, frame)
  std::vector<VectorXf> queries(imagined);
  for (int k = 0; k < imagined; ++k) {
    queries[k].resize(da + dh);
    queries[k] << inputs.arm.codebook.col(im.esn.arm_bmu[k]), inputs.hand.codebook.col(im.esn.hand_bmu[k]);
  }
  std::vector<float> best(imagined, std::numeric_limits<float>::infinity());
  for (int i : split.train) {
    const esn::RawTrialSteps& t = inputs.trials[i];
    for (int s = 0; s < t.steps(); ++s) {
      VectorXf z(da + dh);
      z.head(da) = (t.arm.col(s) - inputs.arm.mean).cwiseQuotient(inputs.arm.stddev);
      z.tail(dh) = (t.hand.col(s) - inputs.hand.mean).cwiseQuotient(inputs.hand.stddev);
      for (int k = 0; k < imagined; ++k) {
        const float d = (z - queries[k]).squaredNorm();
        if (d < best[k]) {
          best[k] = d;
          retrieved[k] = {i, t.frame[s]};
        }
      }
    }
  }
  for (int k = 0; k < imagined; ++k) {
    const TrialRecord& tr = dataset.header.trials[static_cast<std::size_t>(retrieved[k].first)];
    angles[k] = FrameAngles(dataset, tr.start + retrieved[k].second);
  }
  std::vector<VectorXf> smoothed(imagined);
  for (int k = 0; k < imagined; ++k) {
    const int lo = std::max(0, k - 1), hi = std::min(imagined - 1, k + 1);
    smoothed[k] = VectorXf::Zero(kAngleColumns);
    for (int j = lo; j <= hi; ++j) smoothed[k] += angles[j];
    smoothed[k] /= static_cast<float>(hi - lo + 1);
  }

  // Contact sheet: real frames on top, imagined below, at the same steps.
  const sim::RobotModel& model = sim::DefaultRobotModel();
  const render::Camera camera = render::WorkspaceCamera(model, "front");
  render::EglContext egl;
  render::TrialSnapshots snapshots(egl, model, {.width = 320, .height = 240});
  const TrialRecord& trial = dataset.header.trials[static_cast<std::size_t>(position)];
  const sim::ObjectSpec& object = render::TrialObject(dataset, position);
  const int panels = std::max(1, std::min(o.panels, imagined));
  std::vector<int> shown;
  for (int j = 0; j < panels; ++j) shown.push_back(panels == 1 ? 0 : j * (imagined - 1) / (panels - 1));
  auto phase_name = [&](int p) {
    return p >= 0 && p < static_cast<int>(dataset.header.phase_names.size())
               ? dataset.header.phase_names[p]
               : std::string("?");
  };
  std::vector<render::ContactSheetPanel> sheet;
  for (int k : shown) {
    const int frame = e.frame[prefix + k];
    sheet.push_back({snapshots.RenderFrame(dataset, position, frame, camera),
                     "real s" + std::to_string(prefix + k) + " " + phase_name(e.phase[prefix + k])});
  }
  for (int k : shown) {
    const int frame = e.frame[prefix + k];
    std::vector<float> row(kColumnCount);
    for (int c = 0; c < kColumnCount; ++c) row[c] = dataset.frames(trial.start + frame, c);
    for (int j = 0; j < kArmJointCount; ++j) row[col::kArmJointAnglesBegin + j] = smoothed[k][j];
    for (int j = 0; j < 13; ++j) row[col::kFingerAngles + j] = smoothed[k][kArmJointCount + j];
    const render::RobotState state = render::StateFromFrame(row, &object);
    sheet.push_back({snapshots.renderer().Render(render::BuildRobotScene(model, state), camera),
                     "imagined s" + std::to_string(prefix + k) + " " + phase_name(im.esn.phase[k])});
  }
  const std::filesystem::path out(o.out_dir);
  render::WritePng(
      render::ComposeContactSheet(
          sheet, {.title = render::TrialSnapshots::SheetTitle(dataset, position, "front") +
                           ": real (top) and imagined (bottom), " + o.run + " " + o.context +
                           ", prefix " + std::to_string(prefix) + " steps",
                  .columns = panels}),
      out / "imagine_sheet.png");

  // Timeline over the imagined steps. Unknown dominant phases (-1) are drawn as phase 0.
  auto known = [](std::vector<int> v) {
    for (int& p : v) p = std::max(p, 0);
    return v;
  };
  report::PhaseTimelineFigure figure;
  figure.ground_truth.assign(e.phase.begin() + prefix, e.phase.end());
  figure.predictions = {
      {"recognised", std::vector<int>(recognised.begin() + (prefix - grid.warmup_steps), recognised.end())},
      {"imagined", known(im.esn.phase)},
      {"Markov", known(im.markov.phase)}};
  figure.arm_distribution.resize(imagined, kPhaseCount);
  figure.hand_distribution.resize(imagined, kPhaseCount);
  for (int k = 0; k < imagined; ++k) {
    figure.arm_distribution.row(k) = baselines.phases.arm_counts().row(im.esn.arm_bmu[k]);
    figure.hand_distribution.row(k) = baselines.phases.hand_counts().row(im.esn.hand_bmu[k]);
  }
  figure.phase_names = dataset.header.phase_names;
  figure.first_step = prefix;
  figure.title = "Imagined trial " + std::to_string(o.trial);
  report::DrawPhaseTimeline(figure, out / "imagine_timeline.png");

  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::vector<int> retrieved_trial, retrieved_frame;
  for (const auto& [t, f] : retrieved) {
    retrieved_trial.push_back(static_cast<int>(dataset.header.trials[t].index));
    retrieved_frame.push_back(f);
  }
  const nlohmann::json j = {
      {"trial", o.trial}, {"run", o.run}, {"context", o.context}, {"prefix_steps", prefix},
      {"steps", e.steps()}, {"truth", figure.ground_truth},
      {"recognised", figure.predictions[0].labels},
      {"imagined", {{"phase", im.esn.phase}, {"arm_bmu", im.esn.arm_bmu}, {"hand_bmu", im.esn.hand_bmu},
                    {"steps_until_wrong", im.esn.steps_until_wrong},
                    {"in_order_fraction", im.esn.in_order_fraction}}},
      {"markov", {{"phase", im.markov.phase}, {"steps_until_wrong", im.markov.steps_until_wrong},
                  {"in_order_fraction", im.markov.in_order_fraction}}},
      {"retrieved_trial", retrieved_trial}, {"retrieved_frame", retrieved_frame},
      {"panels_steps", shown}, {"git_commit", GitCommit()}, {"seconds", seconds}};
  WriteFileAtomically(out / "imagine.json", j.dump(2) + "\n");
  std::cout << "imagine: trial " << o.trial << ", " << imagined << " imagined steps: "
            << im.esn.steps_until_wrong << " until the first wrong phase (Markov "
            << im.markov.steps_until_wrong << "), in order " << im.esn.in_order_fraction
            << " (Markov " << im.markov.in_order_fraction << "); wrote " << out.string() << " in "
            << seconds << " s\n";
}

}  // namespace

void AddImagineCommand(CLI::App& app, CommandContext& /*context*/) {
  auto o = std::make_shared<ImagineOptions>();
  CLI::App* sub = app.add_subcommand(
      "imagine", "closed-loop imagination of one test trial, rendered beside the real motion");
  sub->add_option("--dataset", o->dataset, "dataset HDF5 file (nicobench generate)")->required();
  sub->add_option("--som", o->som_dir, "directory with som.h5 (nicobench som)")->required();
  sub->add_option("--trial", o->trial, "trial index (a test trial of the split)")->required();
  sub->add_option("--out", o->out_dir, "output directory")->required();
  sub->add_option("--grid", o->grid, "ESN grid config (JSON)")->capture_default_str();
  sub->add_option("--run", o->run, "run of the grid")->capture_default_str();
  sub->add_option("--context", o->context, "context")->capture_default_str();
  sub->add_option("--prefix", o->prefix, "observed steps after the warm-up")
      ->check(CLI::Range(0, 10000))
      ->capture_default_str();
  sub->add_option("--panels", o->panels, "steps shown on the contact sheet")
      ->check(CLI::Range(1, 32))
      ->capture_default_str();
  sub->add_option("--threads", o->threads, "OpenMP threads (0 = all)")->capture_default_str();
  sub->callback([o] { Run(*o); });
}

}  // namespace nicobench::cli
