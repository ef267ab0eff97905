// Each pwmesh subcommand lives in its own cmd_<name>.cpp and registers itself here.
#pragma once

#include <CLI/CLI.hpp>
#include <map>
#include <string>

#include "pwmesh/encoder.h"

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

// --adaptive-neighbours final|level, shared by encode and convert; the same
// names go in encode's JSON.
inline const std::map<std::string, EncodeOptions::Neighbours>& neighboursNames() {
  static const std::map<std::string, EncodeOptions::Neighbours> names{{"final", EncodeOptions::Neighbours::FinalMesh},
                                                                      {"level", EncodeOptions::Neighbours::OwnLevel}};
  return names;
}
inline std::string neighboursName(EncodeOptions::Neighbours n) {
  for (const auto& [name, value] : neighboursNames())
    if (value == n) return name;
  return "";
}
inline void addNeighboursOption(CLI::App& cmd, EncodeOptions::Neighbours& out) {
  cmd.add_option("--adaptive-neighbours", out,
                 "adaptive: look for each vertex's nearest neighbour in the final mesh (default) or in the level that "
                 "introduces it (fewer bits, closer coarse levels, a coarser final level)")
      ->transform(CLI::CheckedTransformer(neighboursNames(), CLI::ignore_case));
}

inline void addSubdivisionOption(CLI::App& cmd, bool& subdivisionAware) {
  cmd.add_flag_callback("--no-subdivision", [&subdivisionAware] { subdivisionAware = false; },
                        "do not try undoing a 1:4 subdivision first");
}

inline void addLiftingOption(CLI::App& cmd, bool& lifting) {
  cmd.add_flag("--lifting", lifting,
               "lifting update step: coarse levels closer to the surface, for a slightly larger stream (uniform precision only)");
}

void addInfoCommand(CLI::App& app, Context& ctx);
void addEncodeCommand(CLI::App& app, Context& ctx);
void addDecodeCommand(CLI::App& app, Context& ctx);
void addVerifyCommand(CLI::App& app, Context& ctx);
void addDistanceCommand(CLI::App& app, Context& ctx);
void addCompareCommand(CLI::App& app, Context& ctx);
void addConvertCommand(CLI::App& app, Context& ctx);
void addRenderCommand(CLI::App& app, Context& ctx);

}  // namespace pwmesh::cli
