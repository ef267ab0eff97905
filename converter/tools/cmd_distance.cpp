// pwmesh distance — placeholder until its issue lands.
#include "command.h"

namespace pwmesh::cli {

void addDistanceCommand(CLI::App& app, Context& ctx) {
  auto* cmd = app.add_subcommand("distance", "(not implemented yet)");
  cmd->callback([&ctx]() { fail(ctx, "distance: not implemented yet"); });
}

}  // namespace pwmesh::cli
