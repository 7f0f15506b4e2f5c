// A parameter set: a list of a model's parameters (owned by its layers) that can be listed,
// zeroed, assigned from another set of the same layout and Polyak-averaged, all in place.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "autodiff/tape.hpp"

namespace mdpo::nn {

using ad::Index;
using ad::Matrix;
using ad::Param;

// A read-only list of parameters: what saving a model needs (its const parameters()).
template <class T>
using ConstParameterList = std::vector<const Param<T>*>;

template <class T>
class ParameterSet {
 public:
  ParameterSet() = default;
  ParameterSet(std::initializer_list<Param<T>*> params) : params_(params) {}

  void add(Param<T>& p) { params_.push_back(&p); }
  void append(const ParameterSet& other) {
    params_.insert(params_.end(), other.params_.begin(), other.params_.end());
  }

  std::size_t size() const { return params_.size(); }
  Param<T>& operator[](std::size_t i) const { return *params_[i]; }
  auto begin() const { return params_.begin(); }
  auto end() const { return params_.end(); }

  Index scalar_count() const {
    Index n = 0;
    for (const Param<T>* p : params_) n += p->value.size();
    return n;
  }

  void zero_grad() const {
    for (Param<T>* p : params_) p->zero_grad();
  }

  // The Euclidean norm of all the gradients together: each parameter's sum of squares in T
  // (Eigen's vectorized reduction: a cast to double per entry cost 3-4% of a SAC update),
  // summed across parameters in double.
  double grad_norm() const {
    double s = 0;
    for (const Param<T>* p : params_) s += static_cast<double>(p->grad.squaredNorm());
    return std::sqrt(s);
  }

  // Throws unless `other` lists parameters of the same shapes in the same order.
  void require_layout(const ParameterSet& other, const char* what) const {
    if (other.size() != size()) {
      throw std::invalid_argument(std::string(what) + ": " + std::to_string(other.size()) +
                                  " parameters for a set of " + std::to_string(size()));
    }
    for (std::size_t i = 0; i < size(); ++i) {
      const Param<T>& a = *params_[i];
      const Param<T>& b = other[i];
      if (a.value.rows() != b.value.rows() || a.value.cols() != b.value.cols()) {
        throw std::invalid_argument(std::string(what) + ": parameter '" + a.name + "' is " +
                                    ad::shape_of(a.value) + " but '" + b.name + "' is " +
                                    ad::shape_of(b.value));
      }
    }
  }

  // this <- source (values only).
  void assign(const ParameterSet& source) const {
    require_layout(source, "assign");
    for (std::size_t i = 0; i < size(); ++i) params_[i]->value = source[i].value;
  }

  // this <- tau * source + (1 - tau) * this: the target-network update.
  void polyak_update(const ParameterSet& source, T tau) const {
    require_layout(source, "polyak_update");
    for (std::size_t i = 0; i < size(); ++i) {
      Matrix<T>& target = params_[i]->value;
      target = tau * source[i].value + (T(1) - tau) * target;
    }
  }

 private:
  std::vector<Param<T>*> params_;
};

}  // namespace mdpo::nn
