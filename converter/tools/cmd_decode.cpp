// pwmesh decode — placeholder until its issue lands.
#include "command.h"

namespace pwmesh::cli {

void addDecodeCommand(CLI::App& app, Context& ctx) {
  auto* cmd = app.add_subcommand("decode", "(not implemented yet)");
  cmd->callback([&ctx]() { fail(ctx, "decode: not implemented yet"); });
}

}  // namespace pwmesh::cli
