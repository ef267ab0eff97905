// pwmesh convert — placeholder until its issue lands.
#include "command.h"

namespace pwmesh::cli {

void addConvertCommand(CLI::App& app, Context& ctx) {
  auto* cmd = app.add_subcommand("convert", "(not implemented yet)");
  cmd->callback([&ctx]() { fail(ctx, "convert: not implemented yet"); });
}

}  // namespace pwmesh::cli
