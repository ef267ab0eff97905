// pwmesh: the command-line front end. Each subcommand is in cmd_<name>.cpp.
#include <cstdio>
#include <iostream>

#include "command.h"

namespace pwmesh::cli {

void fail(Context& ctx, const std::string& message, int code) {
  std::cerr << "pwmesh: " << message << "\n";
  ctx.exitCode = code;
}

}  // namespace pwmesh::cli

int main(int argc, char** argv) {
  using namespace pwmesh::cli;
  CLI::App app{"pwmesh: progressive wavelet mesh compression for glTF"};
  app.footer(kExitCodesHelp);
  app.require_subcommand(1);
  Context ctx;
  addInfoCommand(app, ctx);
  addEncodeCommand(app, ctx);
  addDecodeCommand(app, ctx);
  addVerifyCommand(app, ctx);
  addDistanceCommand(app, ctx);
  addCompareCommand(app, ctx);
  addConvertCommand(app, ctx);
  addRenderCommand(app, ctx);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitUsage;
  } catch (const std::exception& e) {
    // The libraries return errors as values; this is only a last line of defence.
    std::cerr << "pwmesh: internal error: " << e.what() << "\n";
    return kExitError;
  }
  return ctx.exitCode;
}
