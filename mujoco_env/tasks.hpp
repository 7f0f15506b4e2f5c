// The tasks, one file each (config and semantics in one place); make_env finds them by id.
#pragma once

#include <map>
#include <memory>
#include <string>

#include "mujoco_env/env.hpp"

namespace mdpo::env {

// A task's options from its id, "Ant-v4:use_contact_forces=true" -> {use_contact_forces: true}.
using EnvOptions = std::map<std::string, std::string>;

// Throws if options holds anything (each factory first takes the options it knows).
void require_no_options(const std::string& id, const EnvOptions& options);
// Removes `key` from options and returns its value as a bool ("true"/"false"), or fallback.
bool take_bool_option(const std::string& id, EnvOptions& options, const std::string& key,
                      bool fallback);

std::unique_ptr<Env> make_walker2d_v4(const EnvOptions& options);
std::unique_ptr<Env> make_hopper_v4(const EnvOptions& options);
std::unique_ptr<Env> make_inverted_pendulum_v4(const EnvOptions& options);
std::unique_ptr<Env> make_half_cheetah_v4(const EnvOptions& options);
std::unique_ptr<Env> make_ant_v4(const EnvOptions& options);
std::unique_ptr<Env> make_humanoid_v4(const EnvOptions& options);
std::unique_ptr<Env> make_swimmer_v4(const EnvOptions& options);
std::unique_ptr<Env> make_inverted_double_pendulum_v4(const EnvOptions& options);
std::unique_ptr<Env> make_reacher_v4(const EnvOptions& options);

}  // namespace mdpo::env
