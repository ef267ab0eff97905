// pwmesh info — placeholder until its issue lands.
#include "command.h"

namespace pwmesh::cli {

void addInfoCommand(CLI::App& app, Context& ctx) {
  auto* cmd = app.add_subcommand("info", "(not implemented yet)");
  cmd->callback([&ctx]() { fail(ctx, "info: not implemented yet"); });
}

}  // namespace pwmesh::cli
