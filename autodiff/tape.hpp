// The tape: a flat list of nodes in creation order; backward is one reverse sweep over it.
//
// Values, adjoints and scratch of the nodes live in an arena the tape reuses: after reset(),
// building and differentiating a graph of the same shape allocates nothing. Parameters are
// leaves that live outside the tape; backward accumulates into their own `grad` buffers.
#pragma once

#include <deque>
#include <initializer_list>
#include <new>
#include <string>
#include <type_traits>
#include <vector>

#include "autodiff/arena.hpp"
#include "autodiff/tensor.hpp"

namespace mdpo::ad {

template <class T>
class Tape;
template <class T>
struct Node;

// An op's backward: reads the node's adjoint and adds into its inputs' adjoints.
template <class T>
using BackwardFn = void (*)(Tape<T>&, const Node<T>&);

// An op's identity: one static object per op, which nodes point to (compared by address, as a
// string literal's is not guaranteed unique); its name goes into messages. An op whose backward
// `assigns` takes each input's fresh adjoint itself (take_fresh: a product then writes it with
// beta 0); for the others the sweep zeroes a fresh input's adjoint just before they add to it.
struct OpTag {
  const char* name;
  bool assigns = false;
};

template <class T>
struct Node {
  MatrixMap<T> value{nullptr, 0, 0};
  MatrixMap<T> adj{nullptr, 0, 0};    // same shape as value; empty unless needs_grad
  MatrixMap<T> saved{nullptr, 0, 0};  // an intermediate the op keeps for its backward
  BackwardFn<T> backward = nullptr;
  const int* in = nullptr;  // the ids of the n_in input nodes, in the arena
  int n_in = 0;
  const void* state = nullptr;  // the op's own typed state (Tape::set_state), in the arena
  const OpTag* op = nullptr;
  bool needs_grad = false;
  bool is_param = false;  // adj is the parameter's own grad buffer
  // In a backward, adj holds no contribution yet: stale memory, zeroed or overwritten by the
  // first write (not zeroed up front, which cost a pass over every adjoint per backward).
  bool adj_fresh = false;
};

// For an op that assigns: whether `in`'s adjoint is fresh, so the op's write must overwrite it
// rather than add; from then on it is not.
template <class T>
bool take_fresh(Node<T>& in) {
  if (!in.adj_fresh) return false;  // no write: a parameter's node may be read on two threads
  in.adj_fresh = false;
  return true;
}

template <class T>
void zero_if_fresh(Node<T>& n) {
  if (take_fresh(n)) n.adj.setZero();
}

// For an op that assigns: `in`'s adjoint = e if fresh, else += e.
template <class T, class E>
void assign_or_add(Node<T>& in, const E& e) {
  if (take_fresh(in)) {
    in.adj = e;
  } else {
    in.adj += e;
  }
}

// The state a node's op stored with Tape::set_state (a free function: inside a template, a member
// template call would need the `template` keyword).
template <class S, class T>
const S& state_of(const Node<T>& n) {
  return *static_cast<const S*>(n.state);
}

// A trainable tensor that outlives tapes. Backward adds into grad; an optimizer zeroes it.
template <class T>
struct Param {
  Param() = default;
  Param(std::string name_, Index rows, Index cols)
      : name(std::move(name_)),
        value(Matrix<T>::Zero(rows, cols)),
        grad(Matrix<T>::Zero(rows, cols)) {}
  void zero_grad() { grad.setZero(); }

  std::string name;
  Matrix<T> value;
  Matrix<T> grad;
};

// A handle to a node: cheap to copy, valid until the tape's next reset().
template <class T>
class Var {
 public:
  Var() = default;
  Var(Tape<T>* tape, int id) : tape_(tape), id_(id) {}

  Tape<T>& tape() const { return *tape_; }
  int id() const { return id_; }
  const Node<T>& node() const { return tape_->node(id_); }
  const MatrixMap<T>& value() const { return node().value; }
  // The adjoint after a backward of a loss that depends on this node.
  const MatrixMap<T>& grad() const { return node().adj; }
  bool needs_grad() const { return node().needs_grad; }
  Index rows() const { return value().rows(); }
  Index cols() const { return value().cols(); }
  T item() const;  // the value of a 1x1

 private:
  Tape<T>* tape_ = nullptr;
  int id_ = -1;
};

template <class T>
class Tape {
 public:
  Tape() = default;
  Tape(const Tape&) = delete;
  Tape& operator=(const Tape&) = delete;

  // Leaves.
  Var<T> input(const Eigen::Ref<const Matrix<T>>& x);  // copied; no gradient
  Var<T> constant(Index rows, Index cols, T value);    // no gradient
  Var<T> param(Param<T>& p);                           // gradient into p.grad
  Var<T> frozen(const Param<T>& p);                    // p's value, no gradient (not copied)

  // For ops: records a rows x cols node whose value the caller then computes. It needs a
  // gradient if any input does; only then is `backward` kept.
  Var<T> record(const OpTag& op, Index rows, Index cols, std::initializer_list<Var<T>> inputs,
                BackwardFn<T> backward);
  // Keeps the op's state (plain data: flags, constants) with var's node, in the arena; its
  // backward reads it with state_of<S>(node). Allocation-free after the first pass, like values.
  template <class S>
  void set_state(Var<T> var, const S& s) {
    static_assert(std::is_trivially_copyable_v<S> && std::is_trivially_destructible_v<S>,
                  "op state lives in the arena, which runs no destructors");
    static_assert(alignof(S) <= Arena::kAlign);
    S* p = new (arena_.allocate<S>(1)) S(s);
    node(var.id()).state = p;
  }
  // Keeps an intermediate of var's op for its backward (node.saved).
  MatrixMap<T>& save(Var<T> var, Index rows, Index cols);
  // Uninitialized arena storage valid until reset(), for an op's forward or backward.
  MatrixMap<T> scratch(Index rows, Index cols);

  // Adds d(y)/d(param) into every parameter's grad. y must be 1x1. Only the nodes y depends on
  // are visited; their adjoints are zeroed first, so several losses of one graph can be
  // differentiated in turn, each paying only for its own part of the graph.
  void backward(Var<T> y);
  // The same with an explicit cotangent of y's shape (a vector-Jacobian product).
  void backward(Var<T> y, const Eigen::Ref<const Matrix<T>>& seed);

  // Forgets every node and rewinds the arena; the memory stays for the next graph.
  void reset();

  Node<T>& node(int id) { return nodes_[static_cast<std::size_t>(id)]; }
  const Node<T>& node(int id) const { return nodes_[static_cast<std::size_t>(id)]; }
  std::size_t size() const { return size_; }
  std::size_t arena_bytes() const { return arena_.capacity(); }

 private:
  Node<T>& push(const OpTag& op);
  void rebind(MatrixMap<T>& map, Index rows, Index cols);
  // Checks y, marks the nodes it depends on and their adjoints fresh; false if no gradient.
  bool start_backward(Var<T> y);
  void sweep(int last);

  std::deque<Node<T>> nodes_;        // a deque: references stay valid as it grows
  std::size_t size_ = 0;             // nodes in use; the rest are kept for reuse
  std::vector<unsigned char> live_;  // per node: does the current loss depend on it?
  Arena arena_;
};

template <class T>
T Var<T>::item() const {
  const MatrixMap<T>& v = value();
  if (v.rows() != 1 || v.cols() != 1) {
    throw std::invalid_argument("item: expected a 1x1 value, got " + shape_of(v));
  }
  return v(0, 0);
}

extern template class Tape<float>;
extern template class Tape<double>;

}  // namespace mdpo::ad
