// File: train_test_files.h
// What the trainer tests read back from a training's output folder: a file's bytes (to compare
// weights) and the steps train_log.csv logged (to compare a resumed run's log with a straight
// one's).
#pragma once

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace vts::training::testing {

inline std::string ReadAll(const std::filesystem::path& f) {
  std::ifstream in(f, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

inline std::vector<std::string> LoggedSteps(const std::string& out_dir) {
  std::ifstream in(std::filesystem::path(out_dir) / "train_log.csv");
  std::vector<std::string> steps;
  for (std::string line; std::getline(in, line);) steps.push_back(line.substr(0, line.find(',')));
  return steps;
}

}  // namespace vts::training::testing
