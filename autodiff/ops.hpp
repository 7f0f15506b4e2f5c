// The ops of the engine. Each checks its shapes (std::invalid_argument naming the op and the
// shapes), computes its forward with Eigen and records its backward beside it, in the .cpp of
// its family. Formulas: autodiff/DERIVATIVES.md.
//
// Binary elementwise ops broadcast like NumPy on 2-D shapes: each dimension is equal or 1, so
// an R x C operand meets an R x C, a 1 x C row (bias), an R x 1 column (per-sample scalars) or
// a 1 x 1 scalar, on either side.
#pragma once

#include "autodiff/tape.hpp"

namespace mdpo::ad {

template <class T>
struct NonDeduced {
  using type = T;
};
template <class T>
using Scalar = typename NonDeduced<T>::type;  // lets `x * 2.0` work for Var<float>

// ops_linear.cpp
template <class T>
Var<T> matmul(Var<T> a, Var<T> b);  // (R x K)(K x C)
template <class T>
Var<T> linear(Var<T> x, Var<T> w, Var<T> b);  // x W + b, with b a 1 x C row
template <class T>
Var<T> linear_relu(Var<T> x, Var<T> w, Var<T> b);  // max(0, x W + b)
// Two layers of equal shape side by side: [f(x0 W0 + b0)  f(x1 W1 + b1)], f = ReLU or identity,
// where x0 = x1 = x if x has W.rows columns (a shared input) and x = [x0 x1] if it has 2 W.rows.
// Two critics as one graph: on 2+ threads each layer runs whole on its own thread, forward and
// backward, so each core keeps its own critic's data. The same results on any thread count.
template <class T>
Var<T> linear_pair(Var<T> x, Var<T> w0, Var<T> b0, Var<T> w1, Var<T> b1, bool relu);

// ops_binary.cpp (broadcasting)
template <class T>
Var<T> add(Var<T> a, Var<T> b);
template <class T>
Var<T> sub(Var<T> a, Var<T> b);
template <class T>
Var<T> mul(Var<T> a, Var<T> b);
template <class T>
Var<T> div(Var<T> a, Var<T> b);
template <class T>
Var<T> minimum(Var<T> a, Var<T> b);  // ties send the gradient to a
template <class T>
Var<T> maximum(Var<T> a, Var<T> b);  // ties send the gradient to a

// ops_unary.cpp
template <class T>
Var<T> neg(Var<T> x);
template <class T>
Var<T> scale(Var<T> x, Scalar<T> c);  // c x
template <class T>
Var<T> shift(Var<T> x, Scalar<T> c);  // x + c
template <class T>
Var<T> exp(Var<T> x);
template <class T>
Var<T> log(Var<T> x);
template <class T>
Var<T> tanh(Var<T> x);
template <class T>
Var<T> relu(Var<T> x);
template <class T>
Var<T> softplus(Var<T> x);  // log(1 + e^x), stable for any |x|
template <class T>
Var<T> square(Var<T> x);
template <class T>
Var<T> sqrt(Var<T> x);
template <class T>
Var<T> pow(Var<T> x, Scalar<T> p);  // x^p for a constant p
template <class T>
Var<T> clamp(Var<T> x, Scalar<T> lo, Scalar<T> hi);  // zero gradient outside [lo, hi]
template <class T>
Var<T> clamp_st(Var<T> x, Scalar<T> lo, Scalar<T> hi);  // straight through: gradient passes

// ops_shape.cpp
template <class T>
Var<T> concat_cols(Var<T> a, Var<T> b);  // [a b]
template <class T>
Var<T> slice_cols(Var<T> x, Index start, Index count);
template <class T>
Var<T> stop_gradient(Var<T> x);  // the value of x, as a leaf

// ops_reduce.cpp
template <class T>
Var<T> sum(Var<T> x);  // 1 x 1
template <class T>
Var<T> mean(Var<T> x);  // 1 x 1
template <class T>
Var<T> col_sum(Var<T> x);  // over the rows: 1 x C
template <class T>
Var<T> col_mean(Var<T> x);  // over the rows: 1 x C
template <class T>
Var<T> row_sum(Var<T> x);  // over the columns: R x 1
template <class T>
Var<T> row_mean(Var<T> x);  // over the columns: R x 1

// ops_dist.cpp
// Per-dimension log-density of a = tanh(u) with u ~ N(mu, exp(log_std)^2), all R x A:
//   -((u - mu) / sigma)^2 / 2 - log_std - log(2 pi) / 2 - log(1 - tanh(u)^2),
// the squash term in the stable form log(1 - tanh(u)^2) = 2 (log 2 - u - softplus(-2u)).
// row_sum of it is log pi(a|s). squash_eps > 0 takes log(1 - tanh(u)^2 + squash_eps) instead
// (SB2's and the released MDPO code's 1e-6): bounded by -log squash_eps where tanh saturates.
template <class T>
Var<T> tanh_gaussian_log_prob(Var<T> u, Var<T> mu, Var<T> log_std, T squash_eps = T(0));

// Operators: elementwise and broadcasting (matmul is never an operator).
template <class T>
Var<T> operator+(Var<T> a, Var<T> b) {
  return add(a, b);
}
template <class T>
Var<T> operator-(Var<T> a, Var<T> b) {
  return sub(a, b);
}
template <class T>
Var<T> operator*(Var<T> a, Var<T> b) {
  return mul(a, b);
}
template <class T>
Var<T> operator/(Var<T> a, Var<T> b) {
  return div(a, b);
}
template <class T>
Var<T> operator-(Var<T> x) {
  return neg(x);
}
template <class T>
Var<T> operator+(Var<T> x, Scalar<T> c) {
  return shift(x, c);
}
template <class T>
Var<T> operator+(Scalar<T> c, Var<T> x) {
  return shift(x, c);
}
template <class T>
Var<T> operator-(Var<T> x, Scalar<T> c) {
  return shift(x, -c);
}
template <class T>
Var<T> operator-(Scalar<T> c, Var<T> x) {
  return shift(neg(x), c);
}
template <class T>
Var<T> operator*(Var<T> x, Scalar<T> c) {
  return scale(x, c);
}
template <class T>
Var<T> operator*(Scalar<T> c, Var<T> x) {
  return scale(x, c);
}
template <class T>
Var<T> operator/(Var<T> x, Scalar<T> c) {
  return scale(x, Scalar<T>(1) / c);
}

}  // namespace mdpo::ad
