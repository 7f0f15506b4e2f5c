// What the trainer needs of an algorithm: act, take one gradient step on a batch, report its
// losses and entropy coefficient, and save or load its whole state.
#pragma once

#include <cmath>
#include <string>

#include "nn/archive.hpp"
#include "rl/diagnostics.hpp"

namespace mdpo::rl {

struct UpdateMetrics {
  double actor_loss = 0;
  double critic_loss = 0;
  double coef = 0;       // alpha (SAC) or lambda (MDPO), the value used in this step
  double coef_loss = 0;  // 0 when the coefficient is fixed
  double entropy = 0;    // -mean(log pi) of the step's sample: the policy entropy estimate
  UpdateDiagnostics d;   // rl/diagnostics.hpp
  bool all_finite() const {
    return std::isfinite(actor_loss) && std::isfinite(critic_loss) && std::isfinite(coef) &&
           std::isfinite(coef_loss) && std::isfinite(entropy);
  }
};

class Agent {
 public:
  virtual ~Agent() = default;
  virtual const char* coef_name() const = 0;  // "alpha" or "lambda"
  // A 1 x act_dim action in [-1, 1] for a 1 x obs_dim observation; eps is 1 x act_dim noise
  // (ignored when deterministic).
  virtual void act(const Matrix<float>& obs, const Matrix<float>& eps, bool deterministic,
                   Matrix<float>& action) = 0;
  // One gradient step. eps and eps_next are B x act_dim standard normal noise.
  virtual UpdateMetrics update(const Batch<float>& batch, const Matrix<float>& eps,
                               const Matrix<float>& eps_next) = 0;
  virtual TanhGaussianPolicy<float>& policy() = 0;
  virtual void save(nn::TensorArchive& archive) const = 0;
  virtual void load(const nn::TensorArchive& archive) = 0;

  // Where the next update writes its per-sample rows (rl/diagnostics.hpp), if anywhere: the
  // trainer's --probe-steps sets it for the steps asked, null otherwise.
  Probe* probe = nullptr;
};

}  // namespace mdpo::rl
