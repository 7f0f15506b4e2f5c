// Matrix products: matmul, the fused layers linear (x W + b) and linear_relu, and linear_pair
// (two layers of equal shape side by side, one per thread).
#include "autodiff/op_util.hpp"
#include "autodiff/threads.hpp"

#include <omp.h>

namespace mdpo::ad {

namespace {

// d(x W + b) with upstream g: dx = g W^T, dW = x^T g, db = column sums of g. Each into a
// fresh adjoint (take_fresh) overwrites it: the product without adding, beta 0.
template <class T, class G>
void linear_backward(Tape<T>& t, const Node<T>& n, const G& g) {
  Node<T>& x = t.node(n.in[0]);
  Node<T>& w = t.node(n.in[1]);
  Node<T>& b = t.node(n.in[2]);
  if (x.needs_grad) product(x.adj, g, w.value.transpose(), !take_fresh(x));
  if (w.needs_grad) product(w.adj, x.value.transpose(), g, !take_fresh(w));
  if (b.needs_grad) assign_or_add(b, g.colwise().sum());
}

// Each op's identity (tape.hpp); their backwards all assign.
constexpr OpTag kMatmul{"matmul", true}, kLinear{"linear", true}, kLinearRelu{"linear_relu", true},
    kLinearPair{"linear_pair", true};

// y = x W, then y += b (and the ReLU) in one pass while y is in cache. The product writes y
// cold (beta 0), its stores overlapping its arithmetic; filled with b first, y took a pass of
// cache misses of its own (bench/RESULTS.md, session 12).
template <class Y, class T>
void add_bias(Y&& y, const MatrixMap<T>& b, bool relu) {
  if (relu) {
    y = (y.rowwise() + b.row(0)).cwiseMax(T(0));
  } else {
    y.rowwise() += b.row(0);
  }
}

template <class T>
Var<T> record_linear(const OpTag& op, Var<T> x, Var<T> w, Var<T> b, bool relu,
                     BackwardFn<T> backward) {
  detail::require_same_tape(op.name, x, w);
  detail::require_same_tape(op.name, x, b);
  if (x.cols() != w.rows()) {
    detail::shape_error(op.name, "x and W have " + detail::shapes(x, w) + " (x.cols != W.rows)");
  }
  if (b.rows() != 1 || b.cols() != w.cols()) {
    detail::shape_error(op.name,
                        "W and b have " + detail::shapes(w, b) + " (b must be 1 x W.cols)");
  }
  Var<T> y = x.tape().record(op, x.rows(), w.cols(), {x, w, b}, backward);
  MatrixMap<T>& out = detail::out(y);
  product(out, x.value(), w.value(), false);
  add_bias(out, b.value(), relu);
  return y;
}

}  // namespace

template <class T>
Var<T> matmul(Var<T> a, Var<T> b) {
  detail::require_same_tape("matmul", a, b);
  if (a.cols() != b.rows()) {
    detail::shape_error("matmul", detail::shapes(a, b) + " do not fit (a.cols != b.rows)");
  }
  Var<T> y = a.tape().record(kMatmul, a.rows(), b.cols(), {a, b}, [](Tape<T>& t, const Node<T>& n) {
    Node<T>& a = t.node(n.in[0]);
    Node<T>& b = t.node(n.in[1]);
    // d(AB) = dA B + A dB
    if (a.needs_grad) product(a.adj, n.adj, b.value.transpose(), !take_fresh(a));
    if (b.needs_grad) product(b.adj, a.value.transpose(), n.adj, !take_fresh(b));
  });
  product(detail::out(y), a.value(), b.value(), false);
  return y;
}

template <class T>
Var<T> linear(Var<T> x, Var<T> w, Var<T> b) {
  return record_linear<T>(kLinear, x, w, b, false,
                          [](Tape<T>& t, const Node<T>& n) { linear_backward(t, n, n.adj); });
}

template <class T>
Var<T> linear_relu(Var<T> x, Var<T> w, Var<T> b) {
  return record_linear<T>(kLinearRelu, x, w, b, true, [](Tape<T>& t, const Node<T>& n) {
    MatrixMap<T> g = t.scratch(n.adj.rows(), n.adj.cols());
    g.array() = (n.value.array() > T(0)).select(n.adj.array(), T(0));
    linear_backward(t, n, g);
  });
}

namespace {

// linear_pair's state, its layout: group g reads x whole (shared) or x's g-th k columns, and
// writes the output's columns [g n, (g + 1) n); in = {x, w0, b0, w1, b1}. Bit g of mask says
// whether group g's output depends on a parameter being trained, so that a frozen network
// beside a trained one (pi_k beside pi, V_target beside V) costs nothing in the backward.
struct PairLayout {
  bool relu, shared;
  Index k, n;  // each layer's in and out
  int mask;
  Index x0(int g) const { return shared ? 0 : g * k; }
};

// Which of x's groups carry a gradient: both if x needs one, unless x is itself a linear_pair
// output read group by group, whose mask then says it exactly.
template <class T>
int input_mask(const Node<T>& x, bool shared) {
  if (!x.needs_grad) return 0;
  if (!shared && x.op == &kLinearPair) return state_of<PairLayout>(x).mask;
  return 3;
}

// Runs f(0) and f(1): on two threads if there are, each layer's data then staying in one
// core's cache. (An OpenMP region with if(false) would still allocate its team: none here.)
template <class F>
void for_pair(const F& f) {
  if (threads() > 1 && !omp_in_parallel()) {
#pragma omp parallel for num_threads(2) schedule(static, 1)
    for (int grp = 0; grp < 2; ++grp) f(grp);
  } else {
    f(0);
    f(1);
  }
}

template <class T>
void linear_pair_backward(Tape<T>& t, const Node<T>& n) {
  const PairLayout& l = state_of<PairLayout>(n);
  const bool relu = l.relu;
  Node<T>& x = t.node(n.in[0]);
  const int x_mask = input_mask(x, l.shared);
  // Read group by group, x's column blocks are written by the groups that carry a gradient into
  // them: in a fresh adjoint of x, those overwrite their block and the others' are zeroed (a
  // frozen network beside a trained one: half the adjoint zeroed, not all of it and then added).
  bool x_fresh = false;
  if (x.needs_grad && !l.shared) {
    x_fresh = take_fresh(x);
    for (int grp = 0; grp < 2 && x_fresh; ++grp) {
      if (!((l.mask & x_mask) >> grp & 1)) x.adj.middleCols(l.x0(grp), l.k).setZero();
    }
  }
  // Scratch before the threads start: the arena is not thread-safe.
  MatrixMap<T> g = relu ? t.scratch(n.adj.rows(), n.adj.cols()) : n.adj;
  std::array<MatrixMap<T>, 2> dx{MatrixMap<T>(nullptr, 0, 0), MatrixMap<T>(nullptr, 0, 0)};
  if (x.needs_grad && l.shared) {
    for (MatrixMap<T>& d : dx) new (&d) MatrixMap<T>(t.scratch(x.adj.rows(), l.k));
  }
  // With one group to differentiate (a frozen network beside a trained one), that group's
  // products may split by columns over the threads instead (ad::product).
  const bool solo = l.mask != 3;
  auto mul = [solo](auto&& dst, const auto& a, const auto& b, bool add) {
    if (solo) {
      product(dst, a, b, add);
    } else {
      product_here(dst, a, b, add);
    }
  };
  auto group = [&](int grp) {
    if (!(l.mask >> grp & 1)) return;  // nothing trained upstream of this group
    Node<T>& w = t.node(n.in[1 + 2 * grp]);
    Node<T>& b = t.node(n.in[2 + 2 * grp]);
    auto gg = g.middleCols(grp * l.n, l.n);
    if (relu) {
      gg.array() = (n.value.middleCols(grp * l.n, l.n).array() > T(0))
                       .select(n.adj.middleCols(grp * l.n, l.n).array(), T(0));
    }
    auto xg = x.value.middleCols(l.x0(grp), l.k);
    if (w.needs_grad) mul(w.adj, xg.transpose(), gg, !take_fresh(w));
    if (b.needs_grad) assign_or_add(b, gg.colwise().sum());
    if (!(x_mask >> grp & 1)) return;
    if (l.shared) {
      mul(dx[grp], gg, w.value.transpose(), false);
    } else {
      mul(x.adj.middleCols(l.x0(grp), l.k), gg, w.value.transpose(), !x_fresh);
    }
  };
  if (solo) {
    group(l.mask == 2 ? 1 : 0);
  } else {
    for_pair(group);
  }
  if (x.needs_grad && l.shared) {  // in this order on any thread count
    for (int grp = 0; grp < 2; ++grp) {
      if (l.mask >> grp & 1) assign_or_add(x, dx[grp]);
    }
    zero_if_fresh(x);  // no group carried a gradient into x
  }
}

}  // namespace

template <class T>
Var<T> linear_pair(Var<T> x, Var<T> w0, Var<T> b0, Var<T> w1, Var<T> b1, bool relu) {
  const char* op = kLinearPair.name;
  for (Var<T> v : {w0, b0, w1, b1}) detail::require_same_tape(op, x, v);
  if (w0.rows() != w1.rows() || w0.cols() != w1.cols() || b0.rows() != 1 || b1.rows() != 1 ||
      b0.cols() != w0.cols() || b1.cols() != w1.cols()) {
    detail::shape_error(op, "W0, b0, W1, b1 have shapes " + shape_of(w0.value()) + ", " +
                                shape_of(b0.value()) + ", " + shape_of(w1.value()) + ", " +
                                shape_of(b1.value()) + " (need equal W, b 1 x W.cols)");
  }
  const Index k = w0.rows(), n = w0.cols();
  if (x.cols() != k && x.cols() != 2 * k) {
    detail::shape_error(op, "x has shape " + shape_of(x.value()) + " but W is " +
                                shape_of(w0.value()) + " (x.cols must be W.rows or 2 W.rows)");
  }
  Var<T> y =
      x.tape().record(kLinearPair, x.rows(), 2 * n, {x, w0, b0, w1, b1}, linear_pair_backward<T>);
  Node<T>& node = x.tape().node(y.id());
  const bool shared = x.cols() == k;
  const int x_mask = input_mask(x.node(), shared);
  int mask = 0;
  for (int g = 0; g < 2; ++g) {
    const bool trains = (g == 0 ? w0 : w1).needs_grad() || (g == 0 ? b0 : b1).needs_grad();
    if (trains || (x_mask >> g & 1)) mask |= 1 << g;
  }
  const PairLayout l{relu, shared, k, n, mask};
  x.tape().set_state(y, l);
  MatrixMap<T>& out = node.value;
  const MatrixMap<T>& xv = x.value();
  const std::array<const MatrixMap<T>*, 4> p{&w0.value(), &b0.value(), &w1.value(), &b1.value()};
  for_pair([&](int grp) {
    auto yg = out.middleCols(grp * n, n);
    product_here(yg, xv.middleCols(l.x0(grp), k), *p[2 * grp], false);
    add_bias(yg, *p[2 * grp + 1], relu);
  });
  return y;
}

#define MDPO_INSTANTIATE(T)                            \
  template Var<T> matmul(Var<T>, Var<T>);              \
  template Var<T> linear(Var<T>, Var<T>, Var<T>);      \
  template Var<T> linear_relu(Var<T>, Var<T>, Var<T>); \
  template Var<T> linear_pair(Var<T>, Var<T>, Var<T>, Var<T>, Var<T>, bool);
MDPO_INSTANTIATE(float)
MDPO_INSTANTIATE(double)

}  // namespace mdpo::ad
