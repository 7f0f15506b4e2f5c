// A FIFO replay buffer, preallocated to its capacity, sampled uniformly. `terminated` and
// `truncated` are stored apart; on truncation the true final observation is stored as next_obs,
// so a target bootstraps through a time limit.
#pragma once

#include <string>
#include <vector>

#include "autodiff/tensor.hpp"
#include "nn/archive.hpp"
#include "nn/random.hpp"

namespace mdpo::rl {

using ad::Index;
using ad::Matrix;

// A batch of transitions: obs and next_obs B x obs_dim, actions B x act_dim in [-1, 1],
// rewards and terminated B x 1 (terminated is 1 for a true terminal state, 0 otherwise;
// time-limit truncation is not terminal).
template <class T>
struct Batch {
  Matrix<T> obs, actions, rewards, next_obs, terminated;
  std::vector<Index> rows;  // the buffer's rows they came from, in order
  Index size() const { return obs.rows(); }
};

class ReplayBuffer {
 public:
  ReplayBuffer(Index capacity, Index obs_dim, Index act_dim);

  // action in the policy's [-1, 1].
  void add(const double* obs, const float* action, double reward, const double* next_obs,
           bool terminated, bool truncated);
  Index size() const { return size_; }
  Index capacity() const { return obs_.rows(); }

  // Fills `out` (resized once, then reused) with `batch` transitions drawn uniformly with
  // replacement. With timeout_terminal, truncated transitions count as terminal (the released
  // MDPO-Auto code's behaviour).
  void sample(nn::Rng& rng, Index batch, bool timeout_terminal, Batch<float>& out) const;

  void save(nn::TensorArchive& archive, const std::string& prefix) const;
  void load(const nn::TensorArchive& archive, const std::string& prefix);

 private:
  using Rows = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  Rows obs_, next_obs_, actions_;
  Matrix<float> rewards_, terminated_, truncated_;  // capacity x 1
  Index next_ = 0, size_ = 0;
};

}  // namespace mdpo::rl
