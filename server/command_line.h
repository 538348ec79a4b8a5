// File: command_line.h
// FlagfilesFirst: the command line with every --flagfile argument moved to the front, so that
// abseil reads the files before the other flags and a flag given on the command line overrides
// the file whatever the order of the two (abseil alone reads a flagfile where it stands, and
// the later value of a flag wins). The relative order of the files is kept, so a later file still
// overrides an earlier one; arguments after "--" are left where they are.
#pragma once

#include <vector>

namespace vts::server {

// Pointers into argv (argv[0] first); the vector's data() is an argv for absl::ParseCommandLine.
std::vector<char*> FlagfilesFirst(int argc, char** argv);

}  // namespace vts::server
