// Prints a compiled mjModel as text records, one object a line (`body 3 name=leg pos=...`), in
// the record format of the reference dumps the models were authored from, so a model can be
// compared with its target quantities record by record.
#pragma once

#include <mujoco/mujoco.h>

#include <string>

namespace mdpo::env {

std::string dump_model(const mjModel* m);

}  // namespace mdpo::env
