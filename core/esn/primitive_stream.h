// Streaming recognition and prediction, one raw 60 Hz frame at a time: the PhaseRecognizer's
// step (BMUs, u(t), reservoir, Eq. 5) followed by the PrimitivePredictor's readout on the
// same state column, so the current phase and the next H predicted primitives come out of
// one reservoir. It runs exactly the arithmetic of PredictPrimitivesLockstep (fixed-order
// products, FindBmu), so its outputs equal the batch ones bit for bit. Push() does not
// allocate.
#pragma once

#include <vector>

#include "core/esn/phase_recognizer.h"
#include "core/esn/primitive_prediction.h"

namespace nicobench::esn {

struct PrimitiveForecast {
  PhaseEstimate phase;         // the recogniser's estimate of the current step
  std::vector<int> arm_bmu;    // [H] predicted A-SOM BMU at steps t+1 .. t+H
  std::vector<int> hand_bmu;   // [H] predicted H-SOM BMU
  std::vector<int> phase_at;   // [H] their dominant phase (NeuronPhaseTable), -1 if unknown
  // With a TransitionSupport, the support decoder's BMUs and phases (SupportBmus from the
  // current BMUs); else empty.
  std::vector<int> support_arm_bmu, support_hand_bmu, support_phase_at;
};

class PredictingRecognizer {
 public:
  // Keeps references to all arguments (and to the chains of `support`, which may be null).
  // @throws InputError as PhaseRecognizer, or if the predictor's readout does not fit the
  // reservoir, or the support's chains do not cover the maps and the horizon.
  PredictingRecognizer(const Reservoir& reservoir, const RidgeReadout& phase_readout,
                       const PrimitivePredictor& predictor, const NeuronPhaseTable& phases,
                       const InputEncoder& encoder, Context context, int stride = kDefaultStride,
                       int warmup_steps = kDefaultWarmupSteps,
                       const TransitionSupport* support = nullptr);

  void Reset();
  // Feeds the next raw frame; on a reservoir step also refreshes the forecast.
  const PrimitiveForecast& Push(const float* arm_raw, const float* hand_raw,
                                const FrameContext& context);
  const PrimitiveForecast& forecast() const { return forecast_; }
  // The predicted vectors of the last step [predictor.output_rows()].
  const float* outputs() const { return outputs_.data(); }

 private:
  PhaseRecognizer recognizer_;
  const Reservoir* reservoir_;
  const PrimitivePredictor* predictor_;
  const NeuronPhaseTable* phases_;
  TransitionSupport support_;
  bool with_support_ = false;
  PrimitiveForecast forecast_;
  std::vector<DecodeHints> hints_;  // [H], with a support
  VectorXf outputs_;
};

}  // namespace nicobench::esn
