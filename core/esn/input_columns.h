// A sequence's inputs u(t) computed where they are read, instead of stored as a matrix.
//
// The ESN passes read u(t) of every running trial once per step (and the prediction
// targets u(t + h)). Computing it there from a trial's encoded steps (esn_inputs.h:
// EncodedInputColumns) costs a few copies per column and keeps no [D x steps] matrix per
// trial and context, so a process's inputs do not grow with the dataset.
#pragma once

namespace nicobench::esn {

class InputColumns {
 public:
  virtual ~InputColumns() = default;
  virtual int rows() const = 0;
  virtual int steps() const = 0;
  // u(t) [rows()] into `u`: the same values at every call, in any order of t.
  // @pre 0 <= t < steps().
  virtual void Write(int t, float* u) const = 0;
};

}  // namespace nicobench::esn
