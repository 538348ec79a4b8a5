// File: make_seeds.cc
// fuzz_seeds DIR: writes the committed seed corpus (fuzz/corpus/TARGET/seed-*) in each target's
// input format (see the *_fuzzer.cc headers): well-formed requests of every type, PNG/JPEG/raw
// images of the Light-Dark shape sensed from the domain, short episodes on every hosted model,
// snapshots of real sessions, and metrics request heads. Deterministic; `scripts/fuzz.sh seeds` runs it.
#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "fuzz/fuzz_env.h"

namespace vts::fuzz {
namespace {

namespace fs = std::filesystem;

void Write(const fs::path& dir, const std::string& name, const std::string& bytes) {
  fs::create_directories(dir);
  std::ofstream(dir / ("seed-" + name), std::ios::binary) << bytes;
}

std::string Tagged(uint8_t tag, const google::protobuf::Message& message) {
  return std::string(1, static_cast<char>(tag)) + message.SerializeAsString();
}

// One record of fuzz_session's input.
std::string Record(uint8_t op, const google::protobuf::Message& message) {
  const std::string body = message.SerializeAsString();
  std::string out;
  out.push_back(static_cast<char>(op));
  out.push_back(static_cast<char>(body.size() & 0xff));
  out.push_back(static_cast<char>(body.size() >> 8));
  return out + body;
}

Observation Sensed(const domain::Domain& domain, uint64_t seed) {
  Rng rng(seed);
  StateMatrix start;
  domain.SampleInitialStates(rng, 1, start);
  return domain.Sense(start.row(0), rng);
}

std::string Encode(const Observation& o, const char* ext) {
  const cv::Mat rgb(o.height, o.width, CV_8UC3, const_cast<uint8_t*>(o.pixels.data()));
  std::vector<uint8_t> out;
  cv::imencode(ext, rgb, out);
  return std::string(out.begin(), out.end());
}

v1::Observation ObservationProto(const Observation& o, v1::Image::Encoding encoding) {
  v1::Observation proto;
  if (!o.is_image() || encoding == v1::Image::RAW_RGB8) {
    wire::ObservationToProto(o, &proto);
    return proto;
  }
  proto.mutable_image()->set_encoding(encoding);
  proto.mutable_image()->set_data(Encode(o, encoding == v1::Image::PNG ? ".png" : ".jpg"));
  return proto;
}

void RequestSeeds(const fs::path& dir) {
  v1::ResetRequest reset;
  reset.set_model("floor/oracle");
  reset.set_seed(7);
  Write(dir, "reset-plain", Tagged(0, reset));
  reset.mutable_settings()->set_queries(200);
  reset.mutable_settings()->set_time_budget_ms(12.5);
  reset.mutable_settings()->set_max_backup(0.5);
  reset.mutable_filter()->set_num_particles(64);
  reset.mutable_filter()->set_min_proposals(2);
  v1::Region* trap = reset.mutable_task()->add_extra_traps();
  trap->set_x(3);
  trap->set_y(2);
  trap->set_radius(0.5f);
  v1::Region* goal = reset.mutable_task()->mutable_goal();
  goal->set_x(1);
  goal->set_y(1);
  goal->set_width(0.5f);
  goal->set_height(0.5f);
  reset.set_session_id("s-0123456789abcdef0123456789abcdef");
  Write(dir, "reset-settings-task", Tagged(0, reset));

  const domain::Domain& floor = *Registry().FindForSession("floor/oracle").value()->default_domain;
  const domain::Domain& lightdark = *Registry().FindForSession("lightdark/v3").value()->default_domain;
  v1::ObserveRequest observe;
  observe.set_session_id("s-1");
  *observe.mutable_observation() = ObservationProto(Sensed(floor, 1), v1::Image::RAW_RGB8);
  Write(dir, "observe-vector", Tagged(1, observe));
  observe.set_executed_action(2);
  observe.set_expected_step(3);
  for (auto [name, encoding] : {std::pair{"raw", v1::Image::RAW_RGB8}, {"png", v1::Image::PNG},
                                {"jpeg", v1::Image::JPEG}}) {
    *observe.mutable_observation() = ObservationProto(Sensed(lightdark, 2), encoding);
    Write(dir, std::string("observe-image-") + name, Tagged(1, observe));
  }
  v1::PlanRequest plan;
  plan.set_session_id("s-1");
  plan.mutable_settings()->set_queries(50);
  plan.mutable_settings()->set_exploration(2.0);
  plan.mutable_settings()->set_max_depth(10);
  Write(dir, "plan", Tagged(2, plan));
  v1::ObserveAndPlanRequest oap;
  oap.set_session_id("s-1");
  oap.set_reobserve(true);
  *oap.mutable_observation() = ObservationProto(Sensed(floor, 3), v1::Image::RAW_RGB8);
  oap.mutable_settings()->set_particles_per_node(20);
  Write(dir, "observe-and-plan", Tagged(3, oap));
  v1::CloseSessionRequest close;
  close.set_session_id("s-1");
  Write(dir, "close", Tagged(4, close));
  v1::GetBeliefRequest get;
  get.set_session_id("s-1");
  Write(dir, "get-belief", Tagged(5, get));
  Write(dir, "list-models", Tagged(6, v1::ListModelsRequest()));
  v1::GetBeliefResponse belief;
  belief.set_step(2);
  belief.set_num_particles(2);
  belief.set_state_dim(2);
  for (float v : {1.f, 2.f, 3.f, 4.f}) belief.add_states(v);
  belief.add_weights(0.25f);
  belief.add_weights(0.75f);
  Write(dir, "belief-response", Tagged(7, belief));
  v1::PlanResponse plan_resp;
  plan_resp.set_action(1);
  plan_resp.add_action_vector(0.5f);
  plan_resp.mutable_diagnostics()->set_elapsed_ms(3.5);
  plan_resp.mutable_diagnostics()->add_root_actions()->set_q(1.5);
  Write(dir, "plan-response", Tagged(8, plan_resp));
}

void ImageSeeds(const fs::path& dir) {
  const domain::Domain& lightdark = *Registry().FindForSession("lightdark/v3").value()->default_domain;
  const Observation o = Sensed(lightdark, 4);
  const std::string raw(o.pixels.begin(), o.pixels.end());
  Write(dir, "raw", std::string(1, '\0') + raw);
  Write(dir, "png", std::string(1, '\x01') + Encode(o, ".png"));
  Write(dir, "png-crc", std::string(1, '\x0d') + Encode(o, ".png"));
  Write(dir, "jpeg", std::string(1, '\x02') + Encode(o, ".jpg"));
  Write(dir, "jpeg-declared", std::string(1, '\x06') + Encode(o, ".jpg"));
  cv::Mat gray(32, 32, CV_8UC1, cv::Scalar(90));
  std::vector<uint8_t> out;
  cv::imencode(".png", gray, out);
  Write(dir, "png-gray", std::string(1, '\x09') + std::string(out.begin(), out.end()));
  cv::Mat deep(32, 32, CV_16UC3, cv::Scalar(1000, 2000, 3000));
  cv::imencode(".png", deep, out);
  Write(dir, "png-16bit", std::string(1, '\x09') + std::string(out.begin(), out.end()));
}

void SessionSeeds(const fs::path& dir) {
  for (const char* model : {"floor/oracle", "floor/v1", "lightdark/v3"}) {
    const domain::Domain& domain = *Registry().FindForSession(model).value()->default_domain;
    const bool image = domain.spec().image_height > 0;
    std::string input;
    v1::ResetRequest reset;
    reset.set_model(model);
    reset.set_seed(5);
    reset.mutable_filter()->set_num_particles(image ? 16 : 32);
    input += Record(0, reset);
    v1::ObserveRequest first;
    first.set_session_id("0");
    *first.mutable_observation() =
        ObservationProto(Sensed(domain, 6), image ? v1::Image::PNG : v1::Image::RAW_RGB8);
    input += Record(1, first);
    v1::PlanRequest plan;
    plan.set_session_id("0");
    plan.mutable_settings()->set_queries(20);
    input += Record(2, plan);
    for (int step = 0; step < 3; ++step) {
      v1::ObserveAndPlanRequest oap;
      oap.set_session_id("0");
      oap.set_executed_action(step % domain.spec().num_actions);
      oap.set_expected_step(step);
      *oap.mutable_observation() =
          ObservationProto(Sensed(domain, 10 + step), image ? v1::Image::JPEG : v1::Image::RAW_RGB8);
      input += Record(3, oap);
      if (step == 1) input += Record(3, oap);  // a retry, replayed
    }
    v1::ObserveAndPlanRequest sensed;
    sensed.set_session_id("0");
    sensed.set_executed_action(0);
    input += Record(6, sensed);
    v1::GetBeliefRequest get;
    get.set_session_id("0");
    input += Record(4, get);
    input += Record(0x84, get);  // another tenant: NOT_FOUND
    v1::CloseSessionRequest close;
    close.set_session_id("0");
    input += Record(5, close);
    std::string name = model;
    std::replace(name.begin(), name.end(), '/', '-');
    Write(dir, "episode-" + name, input);
  }
}

void SnapshotSeeds(const fs::path& dir) {
  for (const char* model : {"floor/oracle", "floor/v1", "lightdark/v3"}) {
    for (int particles : {8, 100}) {
      v1::FilterSettings filter;
      filter.set_num_particles(particles);
      v1::TaskOverrides task_proto;
      server::Session session;
      session.model = model;
      session.agent = MakeAgent(model, {}, filter, {}, 3).value();
      const domain::Domain& domain = session.agent->domain();
      planner::PlannerWorkspace ws;
      std::optional<int> action;
      for (int t = 0; t < 3; ++t) {
        if (!session.agent->Observe(action, Sensed(domain, 20 + t)).ok()) Fail("seed observe");
        action = session.agent->Plan(StopCondition::Queries(16), ws).value().action;
      }
      session.last_call = server::AppliedCall{2, 0x1234, "reply"};
      // fuzz_snapshot's bit 0: the body alone, the harness appends the digest.
      const std::string bytes = server::SerializeSession(session);
      std::string name = model;
      std::replace(name.begin(), name.end(), '/', '-');
      name += "-" + std::to_string(particles);
      Write(dir, name, std::string(1, '\0') + bytes);
      Write(dir, name + "-body", std::string(1, '\x01') + bytes.substr(0, bytes.size() - 10));
    }
  }
}

// Request heads as a scraper, a browser, a port scanner and a broken client send them.
void MetricsSeeds(const fs::path& dir) {
  Write(dir, "get", "GET /metrics HTTP/1.1\r\nHost: 127.0.0.1:9464\r\nAccept: */*\r\n\r\n");
  Write(dir, "get-query", "GET /metrics?name[]=vts_requests_total HTTP/1.1\r\nHost: x\r\n\r\n");
  Write(dir, "head", "HEAD /metrics HTTP/1.0\n\n");
  Write(dir, "post", "POST /metrics HTTP/1.1\r\nContent-Length: 0\r\n\r\n");
  Write(dir, "other-path", "GET /favicon.ico HTTP/1.1\r\n\r\n");
  Write(dir, "http09", "GET /metrics\r\n\r\n");
  Write(dir, "tls-hello", std::string("\x16\x03\x01\x02\x00\x01\x00\x01\xfc\x03\x03", 11));
}

}  // namespace
}  // namespace vts::fuzz

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_seeds DIR\n");
    return 2;
  }
  const std::filesystem::path dir(argv[1]);
  vts::fuzz::RequestSeeds(dir / "request");
  vts::fuzz::ImageSeeds(dir / "image");
  vts::fuzz::SessionSeeds(dir / "session");
  vts::fuzz::SnapshotSeeds(dir / "snapshot");
  vts::fuzz::MetricsSeeds(dir / "metrics");
  return 0;
}
