// pwmesh encode — placeholder until its issue lands.
#include "command.h"

namespace pwmesh::cli {

void addEncodeCommand(CLI::App& app, Context& ctx) {
  auto* cmd = app.add_subcommand("encode", "(not implemented yet)");
  cmd->callback([&ctx]() { fail(ctx, "encode: not implemented yet"); });
}

}  // namespace pwmesh::cli
