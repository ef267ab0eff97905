// Each pwmesh subcommand lives in its own cmd_<name>.cpp and registers itself here.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace pwmesh::cli {

// Exit codes, documented in `pwmesh --help`.
enum ExitCode : int {
  kExitOk = 0,
  kExitError = 1,      // an input could not be read, or an output could not be written
  kExitUsage = 2,      // bad command-line arguments
  kExitMismatch = 3,   // verify: the files differ
};

// The help footer that lists them (`pwmesh --help`, `pwmesh convert --help`).
inline constexpr const char* kExitCodesHelp =
    "Exit codes: 0 success; 1 an input could not be read or an output not written;\n"
    "            2 bad command-line arguments; 3 verify found a difference.";

struct Context {
  int exitCode = kExitOk;
};

// Prints "pwmesh: <message>" as one line on stderr and sets the exit code.
void fail(Context& ctx, const std::string& message, int code = kExitError);

void addInfoCommand(CLI::App& app, Context& ctx);
void addEncodeCommand(CLI::App& app, Context& ctx);
void addDecodeCommand(CLI::App& app, Context& ctx);
void addVerifyCommand(CLI::App& app, Context& ctx);
void addDistanceCommand(CLI::App& app, Context& ctx);
void addCompareCommand(CLI::App& app, Context& ctx);
void addConvertCommand(CLI::App& app, Context& ctx);
void addRenderCommand(CLI::App& app, Context& ctx);

}  // namespace pwmesh::cli
