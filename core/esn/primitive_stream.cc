#include "core/esn/primitive_stream.h"

#include <algorithm>

#include "core/common/check.h"

namespace nicobench::esn {

PredictingRecognizer::PredictingRecognizer(const Reservoir& reservoir,
                                           const RidgeReadout& phase_readout,
                                           const PrimitivePredictor& predictor,
                                           const NeuronPhaseTable& phases,
                                           const InputEncoder& encoder, Context context, int stride,
                                           int warmup_steps, const TransitionSupport* support)
    : recognizer_(reservoir, phase_readout, encoder, context, stride, warmup_steps),
      reservoir_(&reservoir),
      predictor_(&predictor),
      phases_(&phases),
      support_(support != nullptr ? *support : TransitionSupport{}),
      with_support_(support != nullptr),
      outputs_(VectorXf::Zero(predictor.output_rows())) {
  NB_THROW_UNLESS(predictor.readout().units() == reservoir.units(),
                  "predicting recogniser: predictor has " << predictor.readout().units()
                                                          << " units, reservoir "
                                                          << reservoir.units());
  NB_THROW_UNLESS(predictor.target_dims() <= reservoir.input_dims(),
                  "predicting recogniser: predictor targets do not fit the reservoir inputs");
  forecast_.arm_bmu.assign(predictor.horizon(), -1);
  forecast_.hand_bmu.assign(predictor.horizon(), -1);
  forecast_.phase_at.assign(predictor.horizon(), -1);
  if (!with_support_) return;
  NB_THROW_UNLESS(support_.arm != nullptr && support_.hand != nullptr &&
                      support_.arm->states() == predictor.arm().neurons() &&
                      support_.hand->states() == predictor.hand().neurons() &&
                      support_.arm->max_horizon() >= predictor.horizon() &&
                      support_.hand->max_horizon() >= predictor.horizon(),
                  "predicting recogniser: support: expected both maps' chains up to horizon "
                      << predictor.horizon());
  forecast_.support_arm_bmu.assign(predictor.horizon(), -1);
  forecast_.support_hand_bmu.assign(predictor.horizon(), -1);
  forecast_.support_phase_at.assign(predictor.horizon(), -1);
  hints_.resize(predictor.horizon());
}

void PredictingRecognizer::Reset() {
  recognizer_.Reset();
  forecast_.phase = recognizer_.estimate();
  std::fill(forecast_.arm_bmu.begin(), forecast_.arm_bmu.end(), -1);
  std::fill(forecast_.hand_bmu.begin(), forecast_.hand_bmu.end(), -1);
  std::fill(forecast_.phase_at.begin(), forecast_.phase_at.end(), -1);
  std::fill(forecast_.support_arm_bmu.begin(), forecast_.support_arm_bmu.end(), -1);
  std::fill(forecast_.support_hand_bmu.begin(), forecast_.support_hand_bmu.end(), -1);
  std::fill(forecast_.support_phase_at.begin(), forecast_.support_phase_at.end(), -1);
}

const PrimitiveForecast& PredictingRecognizer::Push(const float* arm_raw, const float* hand_raw,
                                                    const FrameContext& context) {
  forecast_.phase = recognizer_.Push(arm_raw, hand_raw, context);
  if (!forecast_.phase.stepped) return forecast_;
  predictor_->Outputs(recognizer_.state_column(), reservoir_->column_stride(), 1,
                      outputs_.data());
  const int horizon = predictor_->horizon();
  if (with_support_) {
    // The previous step's forecast bounds the searches (DecodeHints): its horizon h + 1
    // predicted this step's horizon h, else its horizon h the step before.
    for (int h = 0; h < horizon; ++h) {
      const int k = h + 1 < horizon ? h + 1 : h;
      hints_[h] = {forecast_.arm_bmu[k], forecast_.hand_bmu[k], forecast_.support_arm_bmu[k],
                   forecast_.support_hand_bmu[k]};
    }
    predictor_->NearestAndSupportBmusOfColumn(
        outputs_.data(), horizon, forecast_.phase.arm_bmu, forecast_.phase.hand_bmu, support_,
        forecast_.arm_bmu.data(), forecast_.hand_bmu.data(), forecast_.support_arm_bmu.data(),
        forecast_.support_hand_bmu.data(), hints_.data());
  } else {
    const int dims = predictor_->target_dims();
    for (int h = 0; h < horizon; ++h) {
      predictor_->NearestBmus(outputs_.data() + h * dims, &forecast_.arm_bmu[h],
                              &forecast_.hand_bmu[h]);
    }
  }
  for (int h = 0; h < horizon; ++h) {
    forecast_.phase_at[h] = phases_->Dominant(forecast_.arm_bmu[h], forecast_.hand_bmu[h]);
    if (!with_support_) continue;
    forecast_.support_phase_at[h] =
        phases_->Dominant(forecast_.support_arm_bmu[h], forecast_.support_hand_bmu[h]);
  }
  return forecast_;
}

}  // namespace nicobench::esn
