#include "core/esn/phase_recognizer.h"

#include "core/common/check.h"

namespace nicobench::esn {

PhaseRecognizer::PhaseRecognizer(const Reservoir& reservoir, const RidgeReadout& readout,
                                 const InputEncoder& encoder, Context context, int stride,
                                 int warmup_steps)
    : reservoir_(&reservoir),
      readout_(&readout),
      encoder_(&encoder),
      context_(context),
      stride_(stride),
      warmup_(warmup_steps),
      column_(reservoir.column_stride()),
      pre_(reservoir.workspace_floats(1)),
      scores_(readout.padded_classes()) {
  NB_THROW_UNLESS(stride >= 1, "esn.stride: expected >= 1, got " << stride);
  NB_THROW_UNLESS(encoder.dims(context) == reservoir.input_dims(),
                  "phase recogniser: " << ContextName(context) << " gives " << encoder.dims(context)
                                       << " inputs, the reservoir takes "
                                       << reservoir.input_dims());
  NB_THROW_UNLESS(readout.units() == reservoir.units(),
                  "phase recogniser: readout has " << readout.units() << " units, reservoir "
                                                   << reservoir.units());
  Reset();
}

void PhaseRecognizer::Reset() {
  reservoir_->ResetColumns(column_.data(), 1);
  frame_ = 0;
  estimate_ = PhaseEstimate{};
}

const PhaseEstimate& PhaseRecognizer::Push(const float* arm_raw, const float* hand_raw,
                                           const FrameContext& context) {
  const bool step_now = frame_ % stride_ == 0;
  ++frame_;
  estimate_.stepped = step_now;
  if (!step_now) return estimate_;
  NB_THROW_UNLESS(!UsesAction(context_) || (context.action >= 0 && context.action < kActionCount),
                  "phase recogniser: " << ContextName(context_)
                                       << ": frame context action: expected 0..6, got "
                                       << context.action);
  // The previous step's BMUs bound the searches.
  const bool previous = estimate_.step >= 0;
  encoder_->FindBmus(arm_raw, hand_raw, &estimate_.arm_bmu, &estimate_.hand_bmu,
                     previous ? estimate_.arm_bmu : -1, previous ? estimate_.hand_bmu : -1);
  encoder_->WriteInput(context_, estimate_.arm_bmu, estimate_.hand_bmu, context.action,
                       context.distance, context.contact, column_.data() + reservoir_->input_row());
  reservoir_->AdvanceColumns(column_.data(), 1, pre_.data());
  readout_->Predict(column_.data(), reservoir_->column_stride(), 1, scores_.data(),
                    &estimate_.phase);
  ++estimate_.step;
  estimate_.warm = estimate_.step >= warmup_;
  return estimate_;
}

}  // namespace nicobench::esn
