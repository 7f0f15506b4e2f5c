// Layers: Linear (weight in x out, bias 1 x out) and MLP, with PyTorch's default
// initialization. A layer owns its parameters; copying a layer copies them (a target network).
#pragma once

#include <string>
#include <vector>

#include "autodiff/ops.hpp"
#include "nn/parameters.hpp"
#include "nn/random.hpp"

namespace mdpo::nn {

using ad::Tape;
using ad::Var;

// Whether a forward pass trains a module's parameters or uses them frozen (no gradient into
// them, e.g. the critics inside the actor loss; gradients still flow to the inputs).
enum class Grad { kTrain, kFrozen };

template <class T>
class Linear {
 public:
  Linear() = default;
  // W and b uniform in +-1/sqrt(in), as torch.nn.Linear's reset_parameters.
  Linear(Index in, Index out, const std::string& name, Rng& rng);

  Var<T> operator()(Tape<T>& t, Var<T> x, bool relu, Grad grad = Grad::kTrain);
  ParameterSet<T> parameters() { return {&weight, &bias}; }
  ConstParameterList<T> parameters() const { return {&weight, &bias}; }
  Index in() const { return weight.value.rows(); }
  Index out() const { return weight.value.cols(); }

  Param<T> weight, bias;
};

template <class T>
class MLP {
 public:
  MLP() = default;
  // sizes = {in, hidden..., out}; ReLU after every layer but the last (and after the last too
  // when relu_last, for a trunk under heads).
  MLP(const std::vector<Index>& sizes, const std::string& name, Rng& rng, bool relu_last = false);

  Var<T> operator()(Tape<T>& t, Var<T> x, Grad grad = Grad::kTrain);
  ParameterSet<T> parameters();
  ConstParameterList<T> parameters() const;
  Index in() const { return layers_.front().in(); }
  Index out() const { return layers_.back().out(); }
  std::vector<Linear<T>>& layers() { return layers_; }
  bool relu_last() const { return relu_last_; }

 private:
  std::vector<Linear<T>> layers_;
  bool relu_last_ = false;
};

// Two MLPs of the same sizes on one input, as one graph of linear_pair layers: R x 2 out,
// [a(x) b(x)]. Twin critics run this way, each on its own thread when there are two.
template <class T>
Var<T> forward_pair(Tape<T>& t, MLP<T>& a, MLP<T>& b, Var<T> x, Grad grad = Grad::kTrain);
// The same with a gradient mode each (a trained network beside a frozen one, e.g. V and V_target)
// and, when x has twice a's input width, x = [x_a x_b]: each network on its own input.
template <class T>
Var<T> forward_pair(Tape<T>& t, MLP<T>& a, MLP<T>& b, Var<T> x, Grad grad_a, Grad grad_b);

extern template class Linear<float>;
extern template class Linear<double>;
extern template class MLP<float>;
extern template class MLP<double>;

}  // namespace mdpo::nn
