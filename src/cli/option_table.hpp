// Every option sdeu itself reads, with its argument, default and meaning:
// the source of `sdeu --help`, of the unknown-option check and of the
// "did you mean" suggestion. Solver options (KSP, PC, SNES) go to PETSc under
// the prefixes -steady_, -lfd_, -unsteady_ and are checked by PETSc's
// options database after the solver has read them.
#pragma once

#include <string>
#include <vector>

namespace sdeu {

enum CommandMask : unsigned {
  kCmdGrid = 1u, kCmdSteady = 2u, kCmdLfd = 4u, kCmdUnsteady = 8u, kCmdRun = 16u, kCmdFlutter = 32u,
  kCmdFlow = kCmdSteady | kCmdLfd | kCmdUnsteady | kCmdRun | kCmdFlutter,
  kCmdAll = 63u,
};

struct OptionInfo {
  const char *name;     // with the leading dash
  const char *argument; // "" for a flag
  const char *fallback; // default as text
  const char *help;
  unsigned commands;    // CommandMask: sub-commands that read it
};

const std::vector<OptionInfo> &option_table();
const OptionInfo *find_option(const std::string &name);

// Closest known option name by edit distance (for "did you mean ..."), or ""
// when nothing is close.
std::string closest_option(const std::string &name, const std::vector<std::string> &extra = {});

std::string options_help(unsigned commands);

} // namespace sdeu
