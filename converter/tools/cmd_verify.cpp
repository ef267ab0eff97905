// pwmesh verify — placeholder until its issue lands.
#include "command.h"

namespace pwmesh::cli {

void addVerifyCommand(CLI::App& app, Context& ctx) {
  auto* cmd = app.add_subcommand("verify", "(not implemented yet)");
  cmd->callback([&ctx]() { fail(ctx, "verify: not implemented yet"); });
}

}  // namespace pwmesh::cli
