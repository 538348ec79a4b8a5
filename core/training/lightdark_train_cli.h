// File: lightdark_train_cli.h
// The `vts-train --domain lightdark` command line: vts_train.cc dispatches here before its Floor
// flag parsing, so the Light-Dark flags live with the Light-Dark trainer.
#pragma once

namespace vts::training {

// True when argv selects --domain lightdark (either "--domain lightdark" or "--domain=lightdark").
bool IsLightDarkTrainCommand(int argc, char** argv);
// Parses the flags, trains, prints a summary; returns the process exit code.
int LightDarkTrainMain(int argc, char** argv);

}  // namespace vts::training
