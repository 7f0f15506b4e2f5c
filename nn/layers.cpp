#include "nn/layers.hpp"

#include <cmath>
#include <stdexcept>

namespace mdpo::nn {

template <class T>
Linear<T>::Linear(Index in, Index out, const std::string& name, Rng& rng)
    : weight(name + ".weight", in, out), bias(name + ".bias", 1, out) {
  if (in <= 0 || out <= 0) {
    throw std::invalid_argument("Linear " + name + ": sizes must be positive, got " +
                                ad::shape_str(in, out));
  }
  const double bound = 1.0 / std::sqrt(static_cast<double>(in));
  rng.fill_uniform(weight.value, -bound, bound);
  rng.fill_uniform(bias.value, -bound, bound);
}

template <class T>
Var<T> Linear<T>::operator()(Tape<T>& t, Var<T> x, bool relu, Grad grad) {
  Var<T> w = grad == Grad::kTrain ? t.param(weight) : t.frozen(weight);
  Var<T> b = grad == Grad::kTrain ? t.param(bias) : t.frozen(bias);
  return relu ? ad::linear_relu(x, w, b) : ad::linear(x, w, b);
}

template <class T>
MLP<T>::MLP(const std::vector<Index>& sizes, const std::string& name, Rng& rng, bool relu_last)
    : relu_last_(relu_last) {
  if (sizes.size() < 2) throw std::invalid_argument("MLP " + name + ": needs at least 2 sizes");
  for (std::size_t i = 0; i + 1 < sizes.size(); ++i) {
    layers_.emplace_back(sizes[i], sizes[i + 1], name + "." + std::to_string(i), rng);
  }
}

template <class T>
Var<T> MLP<T>::operator()(Tape<T>& t, Var<T> x, Grad grad) {
  for (std::size_t i = 0; i < layers_.size(); ++i) {
    const bool relu = i + 1 < layers_.size() || relu_last_;
    x = layers_[i](t, x, relu, grad);
  }
  return x;
}

template <class T>
ParameterSet<T> MLP<T>::parameters() {
  ParameterSet<T> set;
  for (Linear<T>& l : layers_) set.append(l.parameters());
  return set;
}

template <class T>
ConstParameterList<T> MLP<T>::parameters() const {
  ConstParameterList<T> list;
  for (const Linear<T>& l : layers_) {
    for (const Param<T>* p : l.parameters()) list.push_back(p);
  }
  return list;
}

template <class T>
Var<T> forward_pair(Tape<T>& t, MLP<T>& a, MLP<T>& b, Var<T> x, Grad grad) {
  return forward_pair(t, a, b, x, grad, grad);
}

template <class T>
Var<T> forward_pair(Tape<T>& t, MLP<T>& a, MLP<T>& b, Var<T> x, Grad grad_a, Grad grad_b) {
  std::vector<Linear<T>>& la = a.layers();
  std::vector<Linear<T>>& lb = b.layers();
  bool same = la.size() == lb.size() && a.relu_last() == b.relu_last();
  for (std::size_t i = 0; same && i < la.size(); ++i) {
    same = la[i].in() == lb[i].in() && la[i].out() == lb[i].out();
  }
  if (!same) throw std::invalid_argument("forward_pair: the two MLPs differ in sizes");
  auto leaf = [&](Param<T>& p, Grad g) { return g == Grad::kTrain ? t.param(p) : t.frozen(p); };
  for (std::size_t i = 0; i < la.size(); ++i) {
    const bool relu = i + 1 < la.size() || a.relu_last();
    x = ad::linear_pair(x, leaf(la[i].weight, grad_a), leaf(la[i].bias, grad_a),
                        leaf(lb[i].weight, grad_b), leaf(lb[i].bias, grad_b), relu);
  }
  return x;
}

template Var<float> forward_pair(Tape<float>&, MLP<float>&, MLP<float>&, Var<float>, Grad);
template Var<double> forward_pair(Tape<double>&, MLP<double>&, MLP<double>&, Var<double>, Grad);
template Var<float> forward_pair(Tape<float>&, MLP<float>&, MLP<float>&, Var<float>, Grad, Grad);
template Var<double> forward_pair(Tape<double>&, MLP<double>&, MLP<double>&, Var<double>, Grad,
                                  Grad);
template class Linear<float>;
template class Linear<double>;
template class MLP<float>;
template class MLP<double>;

}  // namespace mdpo::nn
