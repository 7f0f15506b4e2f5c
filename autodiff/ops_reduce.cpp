// Reductions: sum and mean over everything, over the rows (col_*) and over the columns (row_*).
#include "autodiff/op_util.hpp"

namespace mdpo::ad {

namespace {

// Each op's identity (tape.hpp).
constexpr OpTag kSum{"sum"}, kMean{"mean"}, kColSum{"col_sum"}, kColMean{"col_mean"},
    kRowSum{"row_sum"}, kRowMean{"row_mean"};

// The backward of every reduction: the input's adjoint gets the output's adjoint broadcast
// back to the input's shape, times a constant (1 for sums, 1/count for means).
template <class T>
struct ReduceScale {
  T k;  // 1 for sums, 1/count for means
};

template <class T>
void reduce_backward(Tape<T>& t, const Node<T>& n) {
  auto adj = t.node(n.in[0]).adj.array();
  const T k = state_of<ReduceScale<T>>(n).k;
  if (n.adj.rows() == 1 && n.adj.cols() == 1) {
    adj += k * n.adj(0, 0);
  } else if (n.adj.rows() == 1) {
    for (Index j = 0; j < adj.cols(); ++j) adj.col(j) += k * n.adj(0, j);
  } else {
    for (Index j = 0; j < adj.cols(); ++j) adj.col(j) += k * n.adj.col(0).array();
  }
}

template <class T>
Var<T> record_reduce(const OpTag& op, Var<T> x, Index rows, Index cols, T k) {
  Var<T> y = x.tape().record(op, rows, cols, {x}, reduce_backward<T>);
  x.tape().set_state(y, ReduceScale<T>{k});
  return y;
}

template <class T>
T inverse(Index n) {
  return n > 0 ? T(1) / static_cast<T>(n) : T(0);
}

}  // namespace

template <class T>
Var<T> sum(Var<T> x) {
  Var<T> y = record_reduce<T>(kSum, x, 1, 1, T(1));
  detail::out(y)(0, 0) = x.value().sum();
  return y;
}

template <class T>
Var<T> mean(Var<T> x) {
  const T k = inverse<T>(x.value().size());
  Var<T> y = record_reduce<T>(kMean, x, 1, 1, k);
  detail::out(y)(0, 0) = k * x.value().sum();
  return y;
}

template <class T>
Var<T> col_sum(Var<T> x) {
  Var<T> y = record_reduce<T>(kColSum, x, 1, x.cols(), T(1));
  detail::out(y) = x.value().colwise().sum();
  return y;
}

template <class T>
Var<T> col_mean(Var<T> x) {
  const T k = inverse<T>(x.rows());
  Var<T> y = record_reduce<T>(kColMean, x, 1, x.cols(), k);
  detail::out(y) = k * x.value().colwise().sum();
  return y;
}

template <class T>
Var<T> row_sum(Var<T> x) {
  Var<T> y = record_reduce<T>(kRowSum, x, x.rows(), 1, T(1));
  detail::out(y) = x.value().rowwise().sum();
  return y;
}

template <class T>
Var<T> row_mean(Var<T> x) {
  const T k = inverse<T>(x.cols());
  Var<T> y = record_reduce<T>(kRowMean, x, x.rows(), 1, k);
  detail::out(y) = k * x.value().rowwise().sum();
  return y;
}

#define MDPO_INSTANTIATE(T)         \
  template Var<T> sum(Var<T>);      \
  template Var<T> mean(Var<T>);     \
  template Var<T> col_sum(Var<T>);  \
  template Var<T> col_mean(Var<T>); \
  template Var<T> row_sum(Var<T>);  \
  template Var<T> row_mean(Var<T>);
MDPO_INSTANTIATE(float)
MDPO_INSTANTIATE(double)

}  // namespace mdpo::ad
