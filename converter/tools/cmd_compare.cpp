// pwmesh compare — placeholder until its issue lands.
#include "command.h"

namespace pwmesh::cli {

void addCompareCommand(CLI::App& app, Context& ctx) {
  auto* cmd = app.add_subcommand("compare", "(not implemented yet)");
  cmd->callback([&ctx]() { fail(ctx, "compare: not implemented yet"); });
}

}  // namespace pwmesh::cli
