// File: command_line.h
// How every vts binary reads its command line, so that flags behave alike in all of them.
//
// ParseCommandLine: sets the usage text, makes --help and --helpshort list the binary's own flags
// (those of its main file and of the shared files it links, such as client/'s TLS flags: abseil's
// default lists only the flags of a file named like the binary, which vts-eval's hyphen never
// matches, and prints "No flags matched"), moves --flagfile arguments first (FlagfilesFirst) and
// parses. --helpfull still lists abseil's own flags too.
//
// RunMain: the whole main of a binary whose work is one absl::Status (vts-eval, vts-client, …):
// parses as above, runs, and reports a failure as "NAME: status" on stderr with exit code 1.
//
// FlagfilesFirst: the command line with every --flagfile argument moved to the front, so that
// abseil reads the files before the other flags and a flag given on the command line overrides
// the file whatever the order of the two (abseil alone reads a flagfile where it stands, and
// the later value of a flag wins). The relative order of the files is kept, so a later file still
// overrides an earlier one; arguments after "--" are left where they are.
#pragma once

#include <vector>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

namespace vts {

// Returns the positional arguments, argv[0] first, as absl::ParseCommandLine does. Exits, as
// abseil does, on --help and on an unknown or malformed flag.
std::vector<char*> ParseCommandLine(int argc, char** argv, absl::string_view usage);

// ParseCommandLine(argc, argv, usage), then run(): main's return value, 0 when it succeeded.
int RunMain(absl::string_view name, int argc, char** argv, absl::string_view usage,
            absl::Status (*run)());

// Pointers into argv (argv[0] first); the vector's data() is an argv for absl::ParseCommandLine.
std::vector<char*> FlagfilesFirst(int argc, char** argv);

}  // namespace vts
