// vts-world: a domain's simulated world (true state, sensor, rewards) behind a line protocol on
// stdin/stdout, so that clients in any language can drive the real C++ simulators while a
// vts-server plans: the Python Light-Dark example gets its camera frames here, and the Python
// Floor simulator is tested against it. One command per line, one JSON object per reply:
//
//   reset SEED        start an episode (start state and sensor noise drawn from SEED, as vts-eval)
//   step ACTION       execute ACTION (0..7)
//   set X Y [THETA]   move the true state (tests); replies with a fresh observation
//
// Reply: {"step", "state", "observation": {"vector": [...]} or {"height", "width", "channels",
// "rgb8_base64"}, "clean": [...] (Floor: the noise-free wall distances), and after a step
// "reward", "reached_goal", "done"}; a bad command gets {"error": "..."} and changes nothing.
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

#include "absl/flags/flag.h"
#include "absl/strings/escaping.h"
#include "absl/strings/str_cat.h"
#include "core/domain/domain_factory.h"
#include "core/domain/floor_positioning.h"
#include "core/eval/environment.h"
#include "core/util/command_line.h"
#include "nlohmann/json.hpp"

ABSL_FLAG(std::string, domain, "floor", "floor, lightdark or lightdark-occlusion");

namespace {

using vts::Observation;

nlohmann::json ObservationJson(const Observation& o) {
  if (!o.is_image()) return {{"vector", o.values}};
  const std::string bytes(o.pixels.begin(), o.pixels.end());
  return {{"height", o.height},
          {"width", o.width},
          {"channels", o.channels},
          {"rgb8_base64", absl::Base64Escape(bytes)}};
}

class World {
 public:
  explicit World(std::unique_ptr<vts::domain::Domain> domain)
      : domain_(std::move(domain)), env_(*domain_) {}

  nlohmann::json Handle(const std::string& line) {
    std::istringstream in(line);
    std::string command;
    in >> command;
    if (command == "reset") {
      uint64_t seed = 0;
      if (!(in >> seed)) return Error("reset needs a seed: reset SEED");
      started_ = true;
      return Reply(env_.Reset(seed));
    }
    if (!started_) return Error(absl::StrCat("'", command.substr(0, 16), "' before reset"));
    if (command == "step") {
      int action = -1;
      if (!(in >> action) || action < 0 || action >= domain_->spec().num_actions) {
        return Error(absl::StrCat("step needs an action in 0..", domain_->spec().num_actions - 1));
      }
      const vts::eval::EnvironmentStep step = env_.Step(action);
      nlohmann::json reply = Reply(step.observation);
      reply["reward"] = step.reward;
      reply["reached_goal"] = step.reached_goal;
      reply["done"] = step.done;
      return reply;
    }
    if (command == "set") {
      Eigen::RowVectorXf state = env_.state();
      for (int k = 0; k < state.size(); ++k) {
        float v = 0;
        if (in >> v) {
          state[k] = v;
        } else if (k < 2) {
          return Error("set needs X Y [THETA]");
        }
      }
      env_.set_state(state);
      return Reply(env_.Sense());
    }
    return Error(absl::StrCat("unknown command '", command.substr(0, 16),
                              "'; use reset SEED, step ACTION or set X Y [THETA]"));
  }

 private:
  static nlohmann::json Error(const std::string& message) { return {{"error", message}}; }

  nlohmann::json Reply(const Observation& observation) const {
    const Eigen::RowVectorXf& s = env_.state();
    nlohmann::json reply = {{"step", env_.steps()},
                            {"state", std::vector<float>(s.data(), s.data() + s.size())},
                            {"observation", ObservationJson(observation)}};
    if (domain_->spec().name == "floor") {
      const auto clean = vts::domain::FloorPositioning::WallDistances(s[0], s[1]);
      reply["clean"] = std::vector<float>(clean.begin(), clean.end());
    }
    return reply;
  }

  std::unique_ptr<vts::domain::Domain> domain_;
  vts::eval::Environment env_;
  bool started_ = false;
};

}  // namespace

int main(int argc, char** argv) {
  vts::ParseCommandLine(
      argc, argv,
      "Serves a domain's simulated world on stdin/stdout: reset SEED | step ACTION | set X Y "
      "[THETA], one JSON reply per line.");
  auto domain = vts::domain::MakeDomain(absl::GetFlag(FLAGS_domain));
  if (!domain.ok()) {
    std::cerr << "vts-world: " << domain.status() << "\n";
    return 1;
  }
  World world(std::move(*domain));
  std::string line;
  while (std::getline(std::cin, line)) {
    if (line.empty()) continue;
    std::cout << world.Handle(line).dump() << std::endl;  // flushed: the client waits per line
  }
  return 0;
}
