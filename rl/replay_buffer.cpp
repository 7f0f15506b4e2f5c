#include "rl/replay_buffer.hpp"

#include <stdexcept>

namespace mdpo::rl {

ReplayBuffer::ReplayBuffer(Index capacity, Index obs_dim, Index act_dim)
    : obs_(capacity, obs_dim),
      next_obs_(capacity, obs_dim),
      actions_(capacity, act_dim),
      rewards_(capacity, 1),
      terminated_(capacity, 1),
      truncated_(capacity, 1) {
  if (capacity <= 0) throw std::invalid_argument("replay buffer: the capacity must be positive");
}

void ReplayBuffer::add(const double* obs, const float* action, double reward,
                       const double* next_obs, bool terminated, bool truncated) {
  for (Index j = 0; j < obs_.cols(); ++j) {
    obs_(next_, j) = static_cast<float>(obs[j]);
    next_obs_(next_, j) = static_cast<float>(next_obs[j]);
  }
  for (Index j = 0; j < actions_.cols(); ++j) actions_(next_, j) = action[j];
  rewards_(next_) = static_cast<float>(reward);
  terminated_(next_) = terminated ? 1.f : 0.f;
  truncated_(next_) = truncated ? 1.f : 0.f;
  next_ = (next_ + 1) % capacity();
  size_ = std::min(size_ + 1, capacity());
}

void ReplayBuffer::sample(nn::Rng& rng, Index batch, bool timeout_terminal,
                          Batch<float>& out) const {
  if (size_ == 0) throw std::logic_error("replay buffer: sampling from an empty buffer");
  if (out.obs.rows() != batch) {
    out.obs.resize(batch, obs_.cols());
    out.next_obs.resize(batch, obs_.cols());
    out.actions.resize(batch, actions_.cols());
    out.rewards.resize(batch, 1);
    out.terminated.resize(batch, 1);
  }
  // Every row first, each prefetched, then the copies: in a big buffer every row misses the
  // cache, and the misses then overlap instead of stalling one copy after another (measured:
  // bench_update's BM_ReplaySample, bench/RESULTS.md). The same draws in the same order.
  out.rows.resize(static_cast<std::size_t>(batch));  // allocates only on a new batch size
  for (Index i = 0; i < batch; ++i) {
    const Index k = static_cast<Index>(rng.below(static_cast<std::uint64_t>(size_)));
    out.rows[static_cast<std::size_t>(i)] = k;
    for (const Rows* m : {&obs_, &next_obs_, &actions_}) {
      __builtin_prefetch(m->row(k).data());
      __builtin_prefetch(m->row(k).data() + m->cols() - 1);  // a row may straddle two lines
    }
    for (const Matrix<float>* m : {&rewards_, &terminated_, &truncated_}) {
      __builtin_prefetch(m->data() + k);
    }
  }
  for (Index i = 0; i < batch; ++i) {
    const Index k = out.rows[static_cast<std::size_t>(i)];
    out.obs.row(i) = obs_.row(k);
    out.next_obs.row(i) = next_obs_.row(k);
    out.actions.row(i) = actions_.row(k);
    out.rewards(i) = rewards_(k);
    out.terminated(i) = timeout_terminal ? std::max(terminated_(k), truncated_(k)) : terminated_(k);
  }
}

void ReplayBuffer::save(nn::TensorArchive& a, const std::string& p) const {
  // Only the filled rows: a buffer of capacity 1e6 that holds 20k transitions saves 20k.
  a.put<float>(p + ".obs", Matrix<float>(obs_.topRows(size_)));
  a.put<float>(p + ".next_obs", Matrix<float>(next_obs_.topRows(size_)));
  a.put<float>(p + ".actions", Matrix<float>(actions_.topRows(size_)));
  a.put<float>(p + ".rewards", Matrix<float>(rewards_.topRows(size_)));
  a.put<float>(p + ".terminated", Matrix<float>(terminated_.topRows(size_)));
  a.put<float>(p + ".truncated", Matrix<float>(truncated_.topRows(size_)));
  a.put_int(p + ".next", next_);
  a.put_int(p + ".size", size_);
}

void ReplayBuffer::load(const nn::TensorArchive& a, const std::string& p) {
  const std::int64_t size = a.get_int(p + ".size"), next = a.get_int(p + ".next");
  if (size < 0 || size > capacity() || next < 0 || next >= capacity()) {
    throw nn::FormatError("replay buffer: " + std::to_string(size) +
                          " transitions do not fit a buffer of capacity " +
                          std::to_string(capacity()));
  }
  Matrix<float> obs(size, obs_.cols()), next_obs(size, obs_.cols()), act(size, actions_.cols());
  Matrix<float> r(size, 1), term(size, 1), trunc(size, 1);
  a.get(p + ".obs", obs);
  a.get(p + ".next_obs", next_obs);
  a.get(p + ".actions", act);
  a.get(p + ".rewards", r);
  a.get(p + ".terminated", term);
  a.get(p + ".truncated", trunc);
  if (size < capacity() && next != size) {
    throw nn::FormatError("replay buffer: next slot " + std::to_string(next) + " of a buffer " +
                          "holding " + std::to_string(size) + " transitions (it must be equal)");
  }
  if (!obs.allFinite() || !next_obs.allFinite() || !act.allFinite() || !r.allFinite()) {
    throw nn::FormatError("replay buffer: a stored transition holds NaN or infinity");
  }
  auto flags = [](const Matrix<float>& f) { return (f.array() == 0 || f.array() == 1).all(); };
  if (!flags(term) || !flags(trunc)) {
    throw nn::FormatError("replay buffer: terminated/truncated flags other than 0 and 1");
  }
  obs_.topRows(size) = obs;
  next_obs_.topRows(size) = next_obs;
  actions_.topRows(size) = act;
  rewards_.topRows(size) = r;
  terminated_.topRows(size) = term;
  truncated_.topRows(size) = trunc;
  size_ = size;
  next_ = next;
}

}  // namespace mdpo::rl
