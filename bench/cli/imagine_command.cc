// nicobench imagine --dataset FILE --som DIR --trial K --out DIR [--esn DIR] [--grid FILE]
//                   [--run R5] [--context ctx-all] [--prefix P] [--decoder nearest]
//                   [--panels 8] [--seed S] [--threads T]
// Closed-loop imagination of one test trial (core/esn/imagination.h) with the prediction
// readout loaded from --esn DIR (the model files `nicobench predict` and `reproduce` write:
// the model's own split, normaliser and readouts) or trained as `nicobench predict` trains
// it. Both closed loops run (the nearest-neuron decoder and the support decoder,
// core/esn/imagination.h); --decoder chooses the one decoded into robot motion by retrieval:
// for each imagined step the training step whose z-scored arm + hand features are nearest
// to the imagined BMU weight vectors, and the logged arm and finger joint angles of that
// frame, smoothed with a centred 3-step moving average. Writes DIR/imagine_sheet.png (one
// row real, one row imagined, at the same steps, EGL), DIR/imagine_timeline.png (true,
// recognised, imagined and Markov phases) and DIR/imagine.json.
#include <filesystem>
#include <iostream>
#include <limits>
#include <optional>

#include "bench/cli/esn_inputs_loader.h"
#include "bench/cli/subcommand.h"
#include "bench/pipeline/esn_grid.h"
#include "bench/pipeline/prediction_stage.h"
#include "bench/pipeline/stopwatch.h"
#include "bench/report/figures_timeline.h"
#include "core/common/build_info.h"
#include "core/common/check.h"
#include "core/common/output_file.h"
#include "core/common/parallelism.h"
#include "core/esn/imagination.h"
#include "datasets/dataset_io.h"
#include "datasets/esn_model_file.h"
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
  std::string decoder = "nearest";  // or "support"
  std::string esn_dir;  // with prediction_models/ (nicobench predict, reproduce's esn/)
  int panels = 8;
  long long seed = -1;  // < 0: the grid file's
  int threads = 0;
};

std::filesystem::path PredictionModelPath(const ImagineOptions& o) {
  return std::filesystem::path(o.esn_dir) /
         pipeline::PredictionModelFile(o.run, esn::ParseContext(o.context, "--context"));
}

// The run's model with its prediction readout.
datasets::EsnModel LoadPredictionModel(const ImagineOptions& o) {
  const std::filesystem::path path = PredictionModelPath(o);
  NB_THROW_UNLESS(std::filesystem::is_regular_file(path),
                  "--esn: expected " << path.string()
                                     << " (written by nicobench predict or reproduce)");
  datasets::EsnModel m = datasets::ReadEsnModel(path);
  NB_THROW_UNLESS(m.prediction.has_value(),
                  path.string() << ": expected a model with a prediction readout (/prediction)");
  NB_THROW_UNLESS(m.run == o.run && esn::ContextName(m.context) == o.context,
                  path.string() << ": expected run " << o.run << " " << o.context << ", got "
                                << m.run << " " << esn::ContextName(m.context));
  return m;
}

// Test trials = those the model was scored on; training trials = all others.
esn::TrialSplit SplitOfModel(const datasets::EsnModel& m, std::size_t trials) {
  esn::TrialSplit split;
  std::vector<bool> is_test(trials, false);
  for (const esn::TrialPredictions& t : m.test) {
    NB_THROW_UNLESS(t.trial_id >= 0 && static_cast<std::size_t>(t.trial_id) < trials,
                    "--esn: model test trial " << t.trial_id << ": expected < " << trials
                                               << " (the dataset's trials)");
    is_test[t.trial_id] = true;
  }
  for (std::size_t i = 0; i < trials; ++i) {
    (is_test[i] ? split.test : split.train).push_back(static_cast<int>(i));
  }
  return split;
}

esn::TrialSplit GridSplit(const std::vector<esn::RawTrialSteps>& trials,
                          const pipeline::EsnGrid& grid) {
  std::vector<int> actions;
  for (const esn::RawTrialSteps& t : trials) actions.push_back(t.action);
  return esn::StratifiedSplit(actions, grid.train_fraction, grid.seed);
}

// The logged joint angles of one dataset frame [kAngleColumns].
VectorXf FrameAngles(const Dataset& dataset, std::int64_t row) {
  VectorXf q(kAngleColumns);
  for (int j = 0; j < kArmJointCount; ++j) q[j] = dataset.frames(row, col::kArmJointAnglesBegin + j);
  for (int j = 0; j < 13; ++j) q[kArmJointCount + j] = dataset.frames(row, col::kFingerAngles + j);
  return q;
}

// The steps of `t` the training split is searched over, z-scored like the codebooks.
VectorXf ZScoredStep(const pipeline::EsnInputs& inputs, const esn::RawTrialSteps& t, int s) {
  const int da = inputs.arm.dims(), dh = inputs.hand.dims();
  VectorXf z(da + dh);
  z.head(da) = (t.arm.col(s) - inputs.arm.mean).cwiseQuotient(inputs.arm.stddev);
  z.tail(dh) = (t.hand.col(s) - inputs.hand.mean).cwiseQuotient(inputs.hand.stddev);
  return z;
}

// Imagined BMUs decoded into motion by retrieval.
struct RetrievedMotion {
  std::vector<std::pair<int, int>> source;  // (trial position, frame) of each imagined step
  std::vector<VectorXf> angles;             // smoothed joint angles [kAngleColumns] per step
};

// For each imagined step, the training step whose z-scored features are nearest to the
// imagined BMU weight vectors, and its frame's joint angles, smoothed with a centred
// 3-step moving average.
RetrievedMotion RetrieveMotion(const Dataset& dataset, const pipeline::EsnInputs& inputs,
                               const esn::TrialSplit& split, const esn::ImaginedRun& imagined) {
  const int n = static_cast<int>(imagined.phase.size());
  const int da = inputs.arm.dims(), dh = inputs.hand.dims();
  std::vector<VectorXf> queries(n);
  for (int k = 0; k < n; ++k) {
    queries[k].resize(da + dh);
    queries[k] << inputs.arm.codebook.col(imagined.arm_bmu[k]),
        inputs.hand.codebook.col(imagined.hand_bmu[k]);
  }
  RetrievedMotion motion;
  motion.source.resize(n);
  std::vector<float> best(n, std::numeric_limits<float>::infinity());
  for (int i : split.train) {
    const esn::RawTrialSteps& t = inputs.trials[i];
    for (int s = 0; s < t.steps(); ++s) {
      const VectorXf z = ZScoredStep(inputs, t, s);
      for (int k = 0; k < n; ++k) {
        const float d = (z - queries[k]).squaredNorm();
        if (d < best[k]) {
          best[k] = d;
          motion.source[k] = {i, t.frame[s]};
        }
      }
    }
  }
  std::vector<VectorXf> angles(n);
  for (int k = 0; k < n; ++k) {
    const TrialRecord& tr = dataset.header.trials[static_cast<std::size_t>(motion.source[k].first)];
    angles[k] = FrameAngles(dataset, tr.start + motion.source[k].second);
  }
  motion.angles.resize(n);
  for (int k = 0; k < n; ++k) {
    const int lo = std::max(0, k - 1), hi = std::min(n - 1, k + 1);
    motion.angles[k] = VectorXf::Zero(kAngleColumns);
    for (int j = lo; j <= hi; ++j) motion.angles[k] += angles[j];
    motion.angles[k] /= static_cast<float>(hi - lo + 1);
  }
  return motion;
}

// What one imagination run produced, for the figures and imagine.json.
struct ImagineRun {
  std::int64_t position = 0;  // the trial's position in the dataset
  int warmup = 0, prefix = 0;
  const esn::EncodedTrial* trial = nullptr;
  esn::Imagination imagination;
  bool support_decoder = false;  // --decoder support
  std::vector<int> recognised;  // phase per step after the warm-up
  RetrievedMotion motion;

  // The loop --decoder chose: the one rendered, retrieved and drawn.
  const esn::ImaginedRun& Imagined() const {
    return support_decoder ? imagination.esn_support : imagination.esn;
  }
};

std::string PhaseName(const Dataset& dataset, int phase) {
  return phase >= 0 && phase < static_cast<int>(dataset.header.phase_names.size())
             ? dataset.header.phase_names[phase]
             : std::string("?");
}

// Writes DIR/imagine_sheet.png, real frames on top and imagined below at the same steps;
// returns the steps shown.
std::vector<int> WriteContactSheet(const ImagineOptions& o, const Dataset& dataset,
                                   const ImagineRun& r) {
  const sim::RobotModel& model = sim::DefaultRobotModel();
  const render::Camera camera = render::WorkspaceCamera(model, "front");
  render::EglContext egl;
  render::TrialSnapshots snapshots(egl, model, {.width = 320, .height = 240});
  const TrialRecord& trial = dataset.header.trials[static_cast<std::size_t>(r.position)];
  const sim::ObjectSpec& object = render::TrialObject(dataset, r.position);
  const esn::ImaginedRun& im = r.Imagined();
  const int imagined = static_cast<int>(im.phase.size());
  const int panels = std::max(1, std::min(o.panels, imagined));
  std::vector<int> shown;
  for (int j = 0; j < panels; ++j)
    shown.push_back(panels == 1 ? 0 : j * (imagined - 1) / (panels - 1));
  std::vector<render::ContactSheetPanel> sheet;
  for (int k : shown) {
    const int step = r.prefix + k;
    sheet.push_back(
        {snapshots.RenderFrame(dataset, r.position, r.trial->frame[step], camera),
         "real s" + std::to_string(step) + " " + PhaseName(dataset, r.trial->phase[step])});
  }
  for (int k : shown) {
    const int step = r.prefix + k;
    std::vector<float> row(kColumnCount);
    for (int c = 0; c < kColumnCount; ++c)
      row[c] = dataset.frames(trial.start + r.trial->frame[step], c);
    for (int j = 0; j < kArmJointCount; ++j)
      row[col::kArmJointAnglesBegin + j] = r.motion.angles[k][j];
    for (int j = 0; j < 13; ++j)
      row[col::kFingerAngles + j] = r.motion.angles[k][kArmJointCount + j];
    const render::RobotState state = render::StateFromFrame(row, &object);
    sheet.push_back({snapshots.renderer().Render(render::BuildRobotScene(model, state), camera),
                     "imagined s" + std::to_string(step) + " " + PhaseName(dataset, im.phase[k])});
  }
  render::WritePng(
      render::ComposeContactSheet(
          sheet, {.title = render::TrialSnapshots::SheetTitle(dataset, r.position, "front") +
                           ": real (top) and imagined (bottom), " + o.run + " " + o.context + ", " +
                           o.decoder + " decoder, prefix " + std::to_string(r.prefix) + " steps",
                  .columns = panels}),
      std::filesystem::path(o.out_dir) / "imagine_sheet.png");
  return shown;
}

// The timeline over the imagined steps. Unknown dominant phases (-1) are drawn as phase 0.
report::PhaseTimelineFigure TimelineFigure(const ImagineOptions& o, const Dataset& dataset,
                                           const pipeline::PredictionBaselines& baselines,
                                           const ImagineRun& r) {
  auto known = [](std::vector<int> v) {
    for (int& p : v) p = std::max(p, 0);
    return v;
  };
  const esn::ImaginedRun& im = r.Imagined();
  const int imagined = static_cast<int>(im.phase.size());
  report::PhaseTimelineFigure figure;
  figure.ground_truth.assign(r.trial->phase.begin() + r.prefix, r.trial->phase.end());
  figure.predictions = {
      {"recognised",
       std::vector<int>(r.recognised.begin() + (r.prefix - r.warmup), r.recognised.end())},
      {"imagined", known(im.phase)},
      {"Markov", known(r.imagination.markov.phase)}};
  figure.arm_distribution.resize(imagined, kPhaseCount);
  figure.hand_distribution.resize(imagined, kPhaseCount);
  for (int k = 0; k < imagined; ++k) {
    figure.arm_distribution.row(k) = baselines.phases.arm_counts().row(im.arm_bmu[k]);
    figure.hand_distribution.row(k) = baselines.phases.hand_counts().row(im.hand_bmu[k]);
  }
  figure.phase_names = dataset.header.phase_names;
  figure.first_step = r.prefix;
  figure.title = "Imagined trial " + std::to_string(o.trial);
  return figure;
}

nlohmann::json ImagineJson(const ImagineOptions& o, const Dataset& dataset, const ImagineRun& r,
                           const report::PhaseTimelineFigure& figure, const std::vector<int>& shown,
                           double seconds) {
  std::vector<int> retrieved_trial, retrieved_frame;
  for (const auto& [t, f] : r.motion.source) {
    retrieved_trial.push_back(static_cast<int>(dataset.header.trials[t].index));
    retrieved_frame.push_back(f);
  }
  const esn::ImaginedRun& im = r.Imagined();
  const esn::ImaginedRun& markov = r.imagination.markov;
  auto scores = [](const esn::ImaginedRun& run) {
    return nlohmann::json{{"steps_until_wrong", run.steps_until_wrong},
                          {"in_order_fraction", run.in_order_fraction}};
  };
  return {
      {"trial", o.trial},
      {"run", o.run},
      {"context", o.context},
      {"prefix_steps", r.prefix},
      {"decoder", o.decoder},
      {"steps", r.trial->steps()},
      {"truth", figure.ground_truth},
      {"recognised", figure.predictions[0].labels},
      {"imagined",
       {{"phase", im.phase},
        {"arm_bmu", im.arm_bmu},
        {"hand_bmu", im.hand_bmu},
        {"steps_until_wrong", im.steps_until_wrong},
        {"in_order_fraction", im.in_order_fraction}}},
      {"markov",
       {{"phase", markov.phase},
        {"steps_until_wrong", markov.steps_until_wrong},
        {"in_order_fraction", markov.in_order_fraction}}},
      {"decoders",
       {{"nearest", scores(r.imagination.esn)}, {"support", scores(r.imagination.esn_support)}}},
      {"retrieved_trial", retrieved_trial},
      {"retrieved_frame", retrieved_frame},
      {"panels_steps", shown},
      {"git_commit", GitCommit()},
      {"seconds", seconds}};
}

// The model's prediction readout: loaded from --esn (`stored`), or trained here as
// `nicobench predict` trains it. The predictor refers to `encoder`'s codebooks.
pipeline::TrainedPrediction LoadOrTrainPrediction(
    const std::optional<datasets::EsnModel>& stored, const pipeline::EsnRunSpec& spec,
    esn::Context context, const esn::InputEncoder& encoder, const pipeline::EncodedTrials& encoded,
    const esn::TrialSplit& split, const pipeline::EsnGrid& grid,
    const pipeline::PredictionOptions& options, const Parallelism& parallelism) {
  if (stored) {
    return {stored->MakeReservoir(), stored->MakeReadout(),
            esn::PrimitivePredictor(stored->MakePredictionReadout(), encoder.arm(), encoder.hand(),
                                    options.horizon),
            0};
  }
  return pipeline::TrainPrediction(spec, context,
                                   esn::MakeReservoirMatrix(spec.reservoir).cast<float>(), encoder,
                                   encoded, split.train, grid, options, parallelism);
}

void Run(const ImagineOptions& o) {
  const auto start = pipeline::StageClock::now();
  const Parallelism parallelism(o.threads);
  NB_THROW_UNLESS(o.seed < 0 || o.esn_dir.empty(),
                  "--seed: expected no --esn with it (a model file holds its own split and "
                  "reservoir)");
  pipeline::EsnGrid grid = pipeline::LoadEsnGrid(o.grid);
  if (o.seed >= 0) pipeline::ReseedEsnGrid(grid, static_cast<std::uint64_t>(o.seed));
  const esn::Context context = esn::ParseContext(o.context, "--context");
  const pipeline::EsnRunSpec& spec = pipeline::FindEsnRun(grid, o.run);
  NB_THROW_UNLESS(std::filesystem::is_regular_file(o.dataset),
                  "--dataset: expected an existing dataset file, got '" << o.dataset << "'");
  std::cerr << "imagine: reading " << o.dataset << "\n";
  const Dataset dataset = ReadDataset(o.dataset);
  ImagineRun r;
  r.position = render::FindTrial(dataset, o.trial, o.dataset);
  const std::filesystem::path som_path = std::filesystem::path(o.som_dir) / "som.h5";
  esn::MapWidths widths;
  std::optional<datasets::EsnModel> stored;
  if (!o.esn_dir.empty()) stored = LoadPredictionModel(o);
  const pipeline::EsnInputs inputs =
      LoadEsnInputs(dataset, som_path, stored ? stored->stride : grid.stride, &widths);
  NB_THROW_UNLESS(!stored || (stored->arm_features == inputs.layout.arm_names &&
                              stored->hand_features == inputs.layout.hand_names),
                  PredictionModelPath(o).string()
                      << ": arm_features, hand_features: expected the features of --som's maps");

  const esn::TrialSplit split =
      stored ? SplitOfModel(*stored, inputs.trials.size()) : GridSplit(inputs.trials, grid);
  NB_THROW_UNLESS(std::binary_search(split.test.begin(), split.test.end(), r.position),
                  "--trial: expected a test trial of the "
                      << (stored ? "model's split"
                                 : "grid's split (seed " + std::to_string(grid.seed) +
                                       "; a reproduce run splits with its run "
                                       "seed: pass its esn/ as --esn)")
                      << ", got " << o.trial << " (a training trial)");
  const esn::InputEncoder encoder(
      inputs.arm, inputs.hand,
      stored ? stored->distance : esn::FitDistanceNormaliser(inputs.trials, split.train));
  const pipeline::EncodedTrials encoded =
      pipeline::EncodeTrials(inputs.trials, encoder, parallelism);
  pipeline::PredictionOptions options;
  if (stored) options.horizon = stored->prediction->horizon;
  const pipeline::PredictionBaselines baselines = pipeline::BuildPredictionBaselines(
      encoded, split.train, inputs.arm.neurons(), inputs.hand.neurons(), options.horizon);
  r.warmup = stored ? stored->warmup_steps : grid.warmup_steps;
  const pipeline::TrainedPrediction trained = LoadOrTrainPrediction(
      stored, spec, context, encoder, encoded, split, grid, options, parallelism);

  r.trial = &encoded.trials[r.position];
  const MatrixXf u = esn::BuildInputs(encoder, *r.trial, context);
  r.prefix = r.warmup + o.prefix;
  r.support_decoder = o.decoder == "support";
  const esn::TransitionSupport support{&baselines.arm_chain, &baselines.hand_chain};
  r.imagination = esn::Imagine(trained.reservoir, trained.predictor, baselines.phases,
                               baselines.arm_chain, baselines.hand_chain, u, r.trial->arm_bmu,
                               r.trial->hand_bmu, r.trial->phase, r.prefix, &support);
  esn::LockstepOptions lockstep;
  lockstep.warmup_steps = r.warmup;
  const esn::SequenceRef seq{&u, &r.trial->phase};
  r.recognised = esn::PredictLockstep(trained.reservoir, trained.phase_readout, std::span(&seq, 1),
                                      lockstep, parallelism)[0];
  r.motion = RetrieveMotion(dataset, inputs, split, r.Imagined());

  const std::filesystem::path out(o.out_dir);
  const std::vector<int> shown = WriteContactSheet(o, dataset, r);
  const report::PhaseTimelineFigure figure = TimelineFigure(o, dataset, baselines, r);
  report::DrawPhaseTimeline(figure, out / "imagine_timeline.png");
  const double seconds = pipeline::SecondsSince(start);
  WriteFileAtomically(out / "imagine.json",
                      ImagineJson(o, dataset, r, figure, shown, seconds).dump(2) + "\n");
  const esn::ImaginedRun& im = r.Imagined();
  std::cout << "imagine: trial " << o.trial << ", " << im.phase.size() << " imagined steps ("
            << o.decoder << " decoder): " << im.steps_until_wrong
            << " until the first wrong phase (Markov " << r.imagination.markov.steps_until_wrong
            << "), in order " << im.in_order_fraction << " (Markov "
            << r.imagination.markov.in_order_fraction << "); wrote " << out.string() << " in "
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
  sub->add_option("--esn", o->esn_dir,
                  "load the model from DIR/prediction_models/<run>_<context>.h5 (nicobench "
                  "predict --out DIR, or a reproduce run's esn/) instead of training it");
  sub->add_option("--run", o->run, "run of the grid")->capture_default_str();
  sub->add_option("--context", o->context, "context")->capture_default_str();
  sub->add_option("--prefix", o->prefix, "observed steps after the warm-up")
      ->check(CLI::Range(0, 10000))
      ->capture_default_str();
  sub->add_option("--decoder", o->decoder,
                  "the closed loop decoded into motion and drawn: nearest (the nearest neuron "
                  "to the predicted vector) or support (the nearest among those the training "
                  "chain reaches); imagine.json scores both")
      ->check(CLI::IsMember({"nearest", "support"}))
      ->capture_default_str();
  sub->add_option("--panels", o->panels, "steps shown on the contact sheet")
      ->check(CLI::Range(1, 32))
      ->capture_default_str();
  sub->add_option("--seed", o->seed,
                  "split and reservoir seed when training in place (< 0: the grid file's; "
                  "reproduce uses its run seed)")
      ->capture_default_str();
  sub->add_option("--threads", o->threads, "OpenMP threads (0 = all)")->capture_default_str();
  sub->callback([o] { Run(*o); });
}

}  // namespace nicobench::cli
