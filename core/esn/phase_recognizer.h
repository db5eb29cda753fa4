// Online phase recognition, one raw 60 Hz frame at a time: the deployed form of a trained
// ESN. Every `stride`-th frame (frames 0, stride, 2 stride, ... of a trial) it z-scores the
// raw arm and hand features with the SOMs' statistics, finds both BMUs, builds u(t) from
// the BMU weight vectors (+ context), advances the reservoir (Eqs. 2-3) and evaluates
// Eq. 5; between those frames it keeps the last estimate. It runs exactly the arithmetic of
// the batch evaluation (same encoder, fixed-order products), so its predictions equal the
// lockstep ones step for step. Push() does not allocate.
#pragma once

#include "core/common/eigen_types.h"
#include "core/esn/esn_inputs.h"
#include "core/esn/reservoir.h"
#include "core/esn/ridge_readout.h"

namespace nicobench::esn {

// The optional context of a frame; only what the recogniser's Context uses is read.
struct FrameContext {
  int action = -1;        // 0..6 (ctx-act, ctx-dst, ctx-all)
  float distance = 0.0f;  // raw palm-object distance [m] (ctx-dst, ctx-all)
  float contact = 0.0f;   // 0 or 1 (ctx-all)
};

struct PhaseEstimate {
  int phase = -1;        // current estimate; -1 before the first step of a trial
  bool stepped = false;  // this frame advanced the reservoir
  int step = -1;         // index of the last reservoir step in this trial
  bool warm = false;     // step >= warm-up: the estimate would be scored
  int arm_bmu = -1;      // BMUs of the last step
  int hand_bmu = -1;
};

class PhaseRecognizer {
 public:
  // Keeps references: reservoir, readout and encoder must outlive the recogniser.
  // @throws InputError if dimensions do not fit together or stride < 1.
  PhaseRecognizer(const Reservoir& reservoir, const RidgeReadout& readout,
                  const InputEncoder& encoder, Context context, int stride = kDefaultStride,
                  int warmup_steps = kDefaultWarmupSteps);

  // Start of a new trial: zero state, frame counter 0.
  void Reset();
  // Feeds the next raw frame of the current trial. arm_raw [d_A], hand_raw [d_H] in the
  // units of the dataset. @pre context.action in 0..6 when the context uses it.
  const PhaseEstimate& Push(const float* arm_raw, const float* hand_raw,
                            const FrameContext& context);

  const PhaseEstimate& estimate() const { return estimate_; }
  Context context() const { return context_; }
  int frames_seen() const { return frame_; }
  // The reservoir state column after the last step (reservoir.h layout), for other readouts.
  const float* state_column() const { return column_.data(); }

 private:
  const Reservoir* reservoir_;
  const RidgeReadout* readout_;
  const InputEncoder* encoder_;
  Context context_;
  int stride_;
  int warmup_;
  int frame_ = 0;
  PhaseEstimate estimate_;
  VectorXf column_;  // one reservoir state column
  VectorXf pre_;
  VectorXf scores_;
};

}  // namespace nicobench::esn
