#include "nn/adam.hpp"

#include <algorithm>
#include <cmath>

#include "nn/archive.hpp"

namespace mdpo::nn {

template <class T>
Adam<T>::Adam(ParameterSet<T> params, AdamOptions options)
    : params_(std::move(params)), options_(options) {
  for (const Param<T>* p : params_) {
    m_.push_back(Matrix<T>::Zero(p->value.rows(), p->value.cols()));
    v_.push_back(Matrix<T>::Zero(p->value.rows(), p->value.cols()));
  }
}

template <class T>
void Adam<T>::step() {
  ++t_;
  const double c1 = 1.0 - std::pow(options_.beta1, static_cast<double>(t_));
  const double c2 = 1.0 - std::pow(options_.beta2, static_cast<double>(t_));
  const T b1 = T(options_.beta1), b2 = T(options_.beta2), eps = T(options_.eps);
  const T step_size = T(options_.lr / c1), inv_sqrt_c2 = T(1.0 / std::sqrt(c2));
  // In chunks that stay in L1 between the three lines (one pass over memory, not three). A
  // chunk is a whole number of SIMD packets, so every element takes the same instructions as
  // in one pass of each line.
  constexpr Index kChunk = 2048;
  using Span = Eigen::Map<Eigen::Array<T, Eigen::Dynamic, 1>>;
  for (std::size_t i = 0; i < params_.size(); ++i) {
    Param<T>& p = params_[i];
    const Index size = p.value.size();
    for (Index at = 0; at < size; at += kChunk) {
      const Index len = std::min(kChunk, size - at);
      Span g(p.grad.data() + at, len), m(m_[i].data() + at, len), v(v_[i].data() + at, len);
      Span theta(p.value.data() + at, len);
      m = b1 * m + (T(1) - b1) * g;
      v = b2 * v + (T(1) - b2) * g.square();
      theta -= step_size * m / (v.sqrt() * inv_sqrt_c2 + eps);
    }
  }
}

template <class T>
void Adam<T>::save(TensorArchive& archive, const std::string& prefix) const {
  archive.put_int(prefix + ".step", t_);
  for (std::size_t i = 0; i < params_.size(); ++i) {
    archive.put(prefix + ".m." + params_[i].name, m_[i]);
    archive.put(prefix + ".v." + params_[i].name, v_[i]);
  }
}

template <class T>
void Adam<T>::load(const TensorArchive& archive, const std::string& prefix) {
  const std::int64_t t = archive.get_int(prefix + ".step");
  // No run takes 10^12 steps; INT64_MAX overflowed the bias correction into NaN on the next step.
  if (t < 0 || t > 1'000'000'000'000) {
    throw FormatError(prefix + ".step: out of range (" + std::to_string(t) + ")");
  }
  for (std::size_t i = 0; i < params_.size(); ++i) {
    const std::string v = prefix + ".v." + params_[i].name;
    archive.check_finite<T>(prefix + ".m." + params_[i].name, m_[i].rows(), m_[i].cols());
    archive.check_finite<T>(v, v_[i].rows(), v_[i].cols());
    Matrix<T> second(v_[i].rows(), v_[i].cols());
    archive.get(v, second);
    if ((second.array() < T(0)).any()) throw FormatError(v + ": a second moment is negative");
  }
  for (std::size_t i = 0; i < params_.size(); ++i) {
    archive.get(prefix + ".m." + params_[i].name, m_[i]);
    archive.get(prefix + ".v." + params_[i].name, v_[i]);
  }
  t_ = t;
}

template class Adam<float>;
template class Adam<double>;

}  // namespace mdpo::nn
