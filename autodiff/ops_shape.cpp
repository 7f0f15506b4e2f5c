// Shape ops: concat_cols, slice_cols, stop_gradient.
#include "autodiff/op_util.hpp"

namespace mdpo::ad {

namespace {

// Each op's identity (tape.hpp).
constexpr OpTag kConcatCols{"concat_cols"}, kSliceCols{"slice_cols"},
    kStopGradient{"stop_gradient"};

// Where slice_cols starts.
struct SliceStart {
  Index col;
};

}  // namespace

template <class T>
Var<T> concat_cols(Var<T> a, Var<T> b) {
  detail::require_same_tape("concat_cols", a, b);
  if (a.rows() != b.rows())
    detail::shape_error("concat_cols", detail::shapes(a, b) + ": rows differ");
  const Index ca = a.cols();
  Var<T> y = a.tape().record(kConcatCols, a.rows(), ca + b.cols(), {a, b},
                             [](Tape<T>& t, const Node<T>& n) {
                               Node<T>& a = t.node(n.in[0]);
                               Node<T>& b = t.node(n.in[1]);
                               if (a.needs_grad) a.adj += n.adj.leftCols(a.adj.cols());
                               if (b.needs_grad) b.adj += n.adj.rightCols(b.adj.cols());
                             });
  MatrixMap<T>& out = detail::out(y);
  out.leftCols(ca) = a.value();
  out.rightCols(b.cols()) = b.value();
  return y;
}

template <class T>
Var<T> slice_cols(Var<T> x, Index start, Index count) {
  if (start < 0 || count < 0 || start + count > x.cols()) {
    detail::shape_error("slice_cols", "columns [" + std::to_string(start) + ", " +
                                          std::to_string(start + count) + ") outside shape " +
                                          shape_of(x.value()));
  }
  Var<T> y = x.tape().record(kSliceCols, x.rows(), count, {x}, [](Tape<T>& t, const Node<T>& n) {
    t.node(n.in[0]).adj.middleCols(state_of<SliceStart>(n).col, n.adj.cols()) += n.adj;
  });
  x.tape().set_state(y, SliceStart{start});
  detail::out(y) = x.value().middleCols(start, count);
  return y;
}

template <class T>
Var<T> stop_gradient(Var<T> x) {
  Var<T> y = x.tape().record(kStopGradient, x.rows(), x.cols(), {}, nullptr);
  detail::out(y) = x.value();
  return y;
}

#define MDPO_INSTANTIATE(T)                         \
  template Var<T> concat_cols(Var<T>, Var<T>);      \
  template Var<T> slice_cols(Var<T>, Index, Index); \
  template Var<T> stop_gradient(Var<T>);
MDPO_INSTANTIATE(float)
MDPO_INSTANTIATE(double)

}  // namespace mdpo::ad
