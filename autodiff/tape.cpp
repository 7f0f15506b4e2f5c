#include "autodiff/tape.hpp"

#include "autodiff/gemm.hpp"

#include <new>
#include <stdexcept>

namespace mdpo::ad {

namespace {
constexpr OpTag kInput{"input"}, kConstant{"constant"}, kParam{"param"}, kFrozen{"frozen"};
}  // namespace

template <class T>
Node<T>& Tape<T>::push(const OpTag& op) {
  if (size_ == nodes_.size()) nodes_.emplace_back();
  Node<T>& n = nodes_[size_++];
  n.backward = nullptr;
  n.in = nullptr;
  n.n_in = 0;
  n.state = nullptr;
  n.op = &op;
  n.needs_grad = false;
  n.is_param = false;
  n.adj_fresh = false;
  rebind(n.adj, 0, 0);
  rebind(n.saved, 0, 0);
  return n;
}

template <class T>
void Tape<T>::rebind(MatrixMap<T>& map, Index rows, Index cols) {
  T* data = rows * cols > 0 ? arena_.allocate<T>(static_cast<std::size_t>(rows * cols)) : nullptr;
  new (&map) MatrixMap<T>(data, rows, cols);  // an Eigen::Map is re-seated by construction
}

template <class T>
Var<T> Tape<T>::input(const Eigen::Ref<const Matrix<T>>& x) {
  Node<T>& n = push(kInput);
  rebind(n.value, x.rows(), x.cols());
  n.value = x;
  return Var<T>(this, static_cast<int>(size_ - 1));
}

template <class T>
Var<T> Tape<T>::constant(Index rows, Index cols, T value) {
  Node<T>& n = push(kConstant);
  rebind(n.value, rows, cols);
  n.value.setConstant(value);
  return Var<T>(this, static_cast<int>(size_ - 1));
}

template <class T>
Var<T> Tape<T>::param(Param<T>& p) {
  if (p.grad.rows() != p.value.rows() || p.grad.cols() != p.value.cols()) {
    throw std::invalid_argument("param '" + p.name + "': grad is " + shape_of(p.grad) +
                                " but value is " + shape_of(p.value));
  }
  Node<T>& n = push(kParam);
  new (&n.value) MatrixMap<T>(p.value.data(), p.value.rows(), p.value.cols());
  new (&n.adj) MatrixMap<T>(p.grad.data(), p.grad.rows(), p.grad.cols());
  n.needs_grad = true;
  n.is_param = true;
  return Var<T>(this, static_cast<int>(size_ - 1));
}

template <class T>
Var<T> Tape<T>::frozen(const Param<T>& p) {
  Node<T>& n = push(kFrozen);
  // Aliases the parameter's storage; no op writes a leaf's value, so the const_cast is safe.
  new (&n.value) MatrixMap<T>(const_cast<T*>(p.value.data()), p.value.rows(), p.value.cols());
  return Var<T>(this, static_cast<int>(size_ - 1));
}

template <class T>
Var<T> Tape<T>::record(const OpTag& op, Index rows, Index cols,
                       std::initializer_list<Var<T>> inputs, BackwardFn<T> backward) {
  bool needs_grad = false;
  for (const Var<T>& v : inputs) {
    if (&v.tape() != this)
      throw std::invalid_argument(std::string(op.name) + ": input from another tape");
    needs_grad = needs_grad || v.needs_grad();
  }
  int* in = inputs.size() > 0 ? arena_.allocate<int>(inputs.size()) : nullptr;
  int k = 0;
  for (const Var<T>& v : inputs) in[k++] = v.id();
  Node<T>& n = push(op);
  n.in = in;
  n.n_in = k;
  rebind(n.value, rows, cols);
  if (needs_grad) {
    n.needs_grad = true;
    n.backward = backward;
    rebind(n.adj, rows, cols);
  }
  return Var<T>(this, static_cast<int>(size_ - 1));
}

template <class T>
MatrixMap<T>& Tape<T>::save(Var<T> var, Index rows, Index cols) {
  Node<T>& n = node(var.id());
  rebind(n.saved, rows, cols);
  return n.saved;
}

template <class T>
MatrixMap<T> Tape<T>::scratch(Index rows, Index cols) {
  MatrixMap<T> m(nullptr, 0, 0);
  rebind(m, rows, cols);
  return m;
}

template <class T>
void Tape<T>::backward(Var<T> y) {
  if (y.rows() != 1 || y.cols() != 1) {
    throw std::invalid_argument("backward: the loss must be 1x1, got " + shape_of(y.value()) +
                                " (pass a seed for a vector-Jacobian product)");
  }
  if (!start_backward(y)) return;
  zero_if_fresh(node(y.id()));
  node(y.id()).adj(0, 0) += T(1);
  sweep(y.id());
}

template <class T>
void Tape<T>::backward(Var<T> y, const Eigen::Ref<const Matrix<T>>& seed) {
  if (seed.rows() != y.rows() || seed.cols() != y.cols()) {
    throw std::invalid_argument("backward: seed is " + shape_of(seed) + " but the output is " +
                                shape_of(y.value()));
  }
  if (!start_backward(y)) return;
  zero_if_fresh(node(y.id()));
  node(y.id()).adj += seed;
  sweep(y.id());
}

template <class T>
bool Tape<T>::start_backward(Var<T> y) {
  if (&y.tape() != this) throw std::invalid_argument("backward: the loss is from another tape");
  if (!y.needs_grad()) return false;  // nothing depends on a parameter
  // Nodes are in creation order, so one reverse pass marks everything y depends on.
  live_.assign(static_cast<std::size_t>(y.id()) + 1, 0);  // capacity is kept: no allocation
  live_[static_cast<std::size_t>(y.id())] = 1;
  for (int i = y.id(); i >= 0; --i) {
    Node<T>& n = node(i);
    if (!live_[static_cast<std::size_t>(i)] || !n.needs_grad) continue;
    for (int k = 0; k < n.n_in; ++k) live_[static_cast<std::size_t>(n.in[k])] = 1;
    if (!n.is_param) n.adj_fresh = true;
  }
  return true;
}

template <class T>
void Tape<T>::sweep(int last) {
  const detail::BackwardSweep marked;  // for Precision::bf16_backward
  for (int i = last; i >= 0; --i) {
    Node<T>& n = node(i);
    if (!live_[static_cast<std::size_t>(i)]) continue;
    zero_if_fresh(n);  // nothing reached it: its gradient is 0
    if (!n.backward) continue;
    if (!n.op->assigns) {
      for (int k = 0; k < n.n_in; ++k) {
        Node<T>& in = node(n.in[k]);
        if (in.needs_grad) zero_if_fresh(in);
      }
    }
    n.backward(*this, n);
  }
}

template <class T>
void Tape<T>::reset() {
  size_ = 0;
  arena_.rewind();
}

template class Tape<float>;
template class Tape<double>;

}  // namespace mdpo::ad
