// Elementwise unary ops: neg, scale, shift, exp, log, tanh, relu, softplus, square, sqrt, pow,
// clamp, clamp_st. A unary node's backward is only kept when its input needs a gradient.
#include <cmath>

#include "autodiff/op_util.hpp"

namespace mdpo::ad {

namespace {

// Each op's identity (tape.hpp).
constexpr OpTag kNeg{"neg"}, kScale{"scale"}, kShift{"shift"}, kExp{"exp"}, kLog{"log"},
    kTanh{"tanh"}, kRelu{"relu"}, kSoftplus{"softplus"}, kSquare{"square"}, kSqrt{"sqrt"},
    kPow{"pow"}, kClamp{"clamp"}, kClampSt{"clamp_st"};

template <class T>
Var<T> record_unary(const OpTag& op, Var<T> x, BackwardFn<T> backward) {
  return x.tape().record(op, x.rows(), x.cols(), {x}, backward);
}

// The constants of scale, pow and clamp.
template <class T>
struct Factor {
  T c;
};
template <class T>
struct Exponent {
  T p;
};
template <class T>
struct Bounds {
  T lo, hi;
};

// The adjoint of a unary node's input, as an array.
template <class T>
auto in_adj(Tape<T>& t, const Node<T>& n) {
  return t.node(n.in[0]).adj.array();
}

template <class T>
auto in_value(Tape<T>& t, const Node<T>& n) {
  return t.node(n.in[0]).value.array();
}

}  // namespace

template <class T>
Var<T> neg(Var<T> x) {
  Var<T> y =
      record_unary<T>(kNeg, x, [](Tape<T>& t, const Node<T>& n) { in_adj(t, n) -= n.adj.array(); });
  detail::out(y) = -x.value();
  return y;
}

template <class T>
Var<T> scale(Var<T> x, Scalar<T> c) {
  Var<T> y = record_unary<T>(kScale, x, [](Tape<T>& t, const Node<T>& n) {
    in_adj(t, n) += state_of<Factor<T>>(n).c * n.adj.array();
  });
  x.tape().set_state(y, Factor<T>{c});
  detail::out(y) = c * x.value();
  return y;
}

template <class T>
Var<T> shift(Var<T> x, Scalar<T> c) {
  Var<T> y = record_unary<T>(kShift, x,
                             [](Tape<T>& t, const Node<T>& n) { in_adj(t, n) += n.adj.array(); });
  detail::out(y).array() = x.value().array() + c;
  return y;
}

template <class T>
Var<T> exp(Var<T> x) {
  Var<T> y = record_unary<T>(kExp, x, [](Tape<T>& t, const Node<T>& n) {
    in_adj(t, n) += n.adj.array() * n.value.array();  // d e^x = e^x dx
  });
  detail::out(y).array() = x.value().array().exp();
  return y;
}

template <class T>
Var<T> log(Var<T> x) {
  Var<T> y = record_unary<T>(kLog, x, [](Tape<T>& t, const Node<T>& n) {
    in_adj(t, n) += n.adj.array() / in_value(t, n);
  });
  detail::out(y).array() = x.value().array().log();
  return y;
}

template <class T>
Var<T> tanh(Var<T> x) {
  Var<T> y = record_unary<T>(kTanh, x, [](Tape<T>& t, const Node<T>& n) {
    in_adj(t, n) += n.adj.array() * (T(1) - n.value.array().square());
  });
  detail::out(y).array() = x.value().array().tanh();
  return y;
}

template <class T>
Var<T> relu(Var<T> x) {
  Var<T> y = record_unary<T>(kRelu, x, [](Tape<T>& t, const Node<T>& n) {
    in_adj(t, n) += (n.value.array() > T(0)).select(n.adj.array(), T(0));
  });
  detail::out(y).array() = x.value().array().max(T(0));
  return y;
}

template <class T>
Var<T> softplus(Var<T> x) {
  Var<T> y = record_unary<T>(kSoftplus, x, [](Tape<T>& t, const Node<T>& n) {
    // sigmoid(x) = 1 / (1 + e^-x): e^-x overflows to inf for very negative x, giving 0.
    in_adj(t, n) += n.adj.array() / (T(1) + (-in_value(t, n)).exp());
  });
  // log(1 + e^x) = max(x, 0) + log1p(e^-|x|): no overflow for large x, no loss for small.
  auto v = x.value().array();
  detail::out(y).array() = v.max(T(0)) + (-v.abs()).exp().log1p();
  return y;
}

template <class T>
Var<T> square(Var<T> x) {
  Var<T> y = record_unary<T>(kSquare, x, [](Tape<T>& t, const Node<T>& n) {
    in_adj(t, n) += T(2) * n.adj.array() * in_value(t, n);
  });
  detail::out(y).array() = x.value().array().square();
  return y;
}

template <class T>
Var<T> sqrt(Var<T> x) {
  Var<T> y = record_unary<T>(kSqrt, x, [](Tape<T>& t, const Node<T>& n) {
    in_adj(t, n) += T(0.5) * n.adj.array() / n.value.array();
  });
  detail::out(y).array() = x.value().array().sqrt();
  return y;
}

template <class T>
Var<T> pow(Var<T> x, Scalar<T> p) {
  Var<T> y = record_unary<T>(kPow, x, [](Tape<T>& t, const Node<T>& n) {
    const T p = state_of<Exponent<T>>(n).p;
    in_adj(t, n) += p * n.adj.array() * in_value(t, n).pow(p - T(1));
  });
  x.tape().set_state(y, Exponent<T>{p});
  detail::out(y).array() = x.value().array().pow(p);
  return y;
}

template <class T>
Var<T> clamp(Var<T> x, Scalar<T> lo, Scalar<T> hi) {
  if (!(lo <= hi)) detail::shape_error("clamp", "lower bound above upper bound");
  Var<T> y = record_unary<T>(kClamp, x, [](Tape<T>& t, const Node<T>& n) {
    auto v = in_value(t, n);
    const Bounds<T>& b = state_of<Bounds<T>>(n);
    in_adj(t, n) += (v > b.lo && v < b.hi).select(n.adj.array(), T(0));
  });
  x.tape().set_state(y, Bounds<T>{lo, hi});
  detail::out(y).array() = x.value().array().max(lo).min(hi);
  return y;
}

template <class T>
Var<T> clamp_st(Var<T> x, Scalar<T> lo, Scalar<T> hi) {
  if (!(lo <= hi)) detail::shape_error("clamp_st", "lower bound above upper bound");
  Var<T> y = record_unary<T>(kClampSt, x, [](Tape<T>& t, const Node<T>& n) {
    in_adj(t, n) += n.adj.array();  // straight through: the clamp is invisible to the gradient
  });
  detail::out(y).array() = x.value().array().max(lo).min(hi);
  return y;
}

#define MDPO_INSTANTIATE(T)                            \
  template Var<T> neg(Var<T>);                         \
  template Var<T> scale(Var<T>, Scalar<T>);            \
  template Var<T> shift(Var<T>, Scalar<T>);            \
  template Var<T> exp(Var<T>);                         \
  template Var<T> log(Var<T>);                         \
  template Var<T> tanh(Var<T>);                        \
  template Var<T> relu(Var<T>);                        \
  template Var<T> softplus(Var<T>);                    \
  template Var<T> square(Var<T>);                      \
  template Var<T> sqrt(Var<T>);                        \
  template Var<T> pow(Var<T>, Scalar<T>);              \
  template Var<T> clamp(Var<T>, Scalar<T>, Scalar<T>); \
  template Var<T> clamp_st(Var<T>, Scalar<T>, Scalar<T>);
MDPO_INSTANTIATE(float)
MDPO_INSTANTIATE(double)

}  // namespace mdpo::ad
