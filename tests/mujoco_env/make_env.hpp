// Test helper: a task as its MujocoEnv, for the tests that read or place its mjData.
#pragma once

#include <doctest/doctest.h>

#include <memory>
#include <string>

#include "mujoco_env/mujoco_base.hpp"

namespace mdpo::env {

inline std::unique_ptr<MujocoEnv> make(const std::string& id) {
  std::unique_ptr<Env> e = make_env(id);
  auto* m = dynamic_cast<MujocoEnv*>(e.get());
  REQUIRE(m != nullptr);
  e.release();
  return std::unique_ptr<MujocoEnv>(m);
}

}  // namespace mdpo::env
