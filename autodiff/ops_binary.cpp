// Elementwise binary ops with broadcasting: add, sub, mul, div, minimum, maximum.
#include "autodiff/op_util.hpp"

namespace mdpo::ad {

using detail::add_reduced;
using detail::expand;

namespace {

// Each op's identity (tape.hpp).
constexpr OpTag kAdd{"add"}, kSub{"sub"}, kMul{"mul"}, kDiv{"div"}, kMinimum{"minimum"},
    kMaximum{"maximum"};

// Records a broadcasting binary op and returns it with both operands at the output's shape.
template <class T>
struct Binary {
  Var<T> y;
  MatrixMap<T> a, b;
};

template <class T>
Binary<T> record_binary(const OpTag& op, Var<T> a, Var<T> b, BackwardFn<T> backward) {
  auto [rows, cols] = detail::broadcast_shape(op.name, a, b);
  Tape<T>& t = a.tape();
  Var<T> y = t.record(op, rows, cols, {a, b}, backward);
  return {y, expand(t, a.value(), rows, cols), expand(t, b.value(), rows, cols)};
}

// The backward's view of a binary node: its adjoint, both inputs, both operands expanded.
template <class T>
struct BinaryGrad {
  BinaryGrad(Tape<T>& t, const Node<T>& n)
      : g(n.adj.array()),
        in_a(t.node(n.in[0])),
        in_b(t.node(n.in[1])),
        a(expand(t, in_a.value, n.adj.rows(), n.adj.cols())),
        b(expand(t, in_b.value, n.adj.rows(), n.adj.cols())) {}
  Eigen::ArrayWrapper<const MatrixMap<T>> g;
  Node<T>& in_a;
  Node<T>& in_b;
  MatrixMap<T> a, b;
};

}  // namespace

template <class T>
Var<T> add(Var<T> a, Var<T> b) {
  auto r = record_binary<T>(kAdd, a, b, [](Tape<T>& t, const Node<T>& n) {
    add_reduced(t.node(n.in[0]), n.adj.array());  // d(a + b) = da + db
    add_reduced(t.node(n.in[1]), n.adj.array());
  });
  detail::out(r.y).array() = r.a.array() + r.b.array();
  return r.y;
}

template <class T>
Var<T> sub(Var<T> a, Var<T> b) {
  auto r = record_binary<T>(kSub, a, b, [](Tape<T>& t, const Node<T>& n) {
    add_reduced(t.node(n.in[0]), n.adj.array());
    add_reduced(t.node(n.in[1]), -n.adj.array());
  });
  detail::out(r.y).array() = r.a.array() - r.b.array();
  return r.y;
}

template <class T>
Var<T> mul(Var<T> a, Var<T> b) {
  auto r = record_binary<T>(kMul, a, b, [](Tape<T>& t, const Node<T>& n) {
    BinaryGrad<T> d(t, n);
    add_reduced(d.in_a, d.g * d.b.array());  // d(ab) = b da + a db
    add_reduced(d.in_b, d.g * d.a.array());
  });
  detail::out(r.y).array() = r.a.array() * r.b.array();
  return r.y;
}

template <class T>
Var<T> div(Var<T> a, Var<T> b) {
  auto r = record_binary<T>(kDiv, a, b, [](Tape<T>& t, const Node<T>& n) {
    BinaryGrad<T> d(t, n);
    add_reduced(d.in_a, d.g / d.b.array());  // d(a/b) = da / b - (a/b) db / b
    add_reduced(d.in_b, -d.g * n.value.array() / d.b.array());
  });
  detail::out(r.y).array() = r.a.array() / r.b.array();
  return r.y;
}

template <class T>
Var<T> minimum(Var<T> a, Var<T> b) {
  auto r = record_binary<T>(kMinimum, a, b, [](Tape<T>& t, const Node<T>& n) {
    BinaryGrad<T> d(t, n);
    auto a_wins = d.a.array() <= d.b.array();
    add_reduced(d.in_a, a_wins.select(d.g, T(0)));
    add_reduced(d.in_b, a_wins.select(T(0), d.g));
  });
  detail::out(r.y).array() = r.a.array().min(r.b.array());
  return r.y;
}

template <class T>
Var<T> maximum(Var<T> a, Var<T> b) {
  auto r = record_binary<T>(kMaximum, a, b, [](Tape<T>& t, const Node<T>& n) {
    BinaryGrad<T> d(t, n);
    auto a_wins = d.a.array() >= d.b.array();
    add_reduced(d.in_a, a_wins.select(d.g, T(0)));
    add_reduced(d.in_b, a_wins.select(T(0), d.g));
  });
  detail::out(r.y).array() = r.a.array().max(r.b.array());
  return r.y;
}

#define MDPO_INSTANTIATE(T)                \
  template Var<T> add(Var<T>, Var<T>);     \
  template Var<T> sub(Var<T>, Var<T>);     \
  template Var<T> mul(Var<T>, Var<T>);     \
  template Var<T> div(Var<T>, Var<T>);     \
  template Var<T> minimum(Var<T>, Var<T>); \
  template Var<T> maximum(Var<T>, Var<T>);
MDPO_INSTANTIATE(float)
MDPO_INSTANTIATE(double)

}  // namespace mdpo::ad
