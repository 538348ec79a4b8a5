#include "client/world_fetch.h"

#include <chrono>

#include <grpcpp/grpcpp.h>

#include "absl/strings/str_cat.h"
#include "wire/status_convert.h"

namespace vts::client {

bool IsBuiltInModel(const std::string& model) {
  return domain::IsReservedWorldName(model.substr(0, model.find('/')));
}

absl::StatusOr<std::shared_ptr<const domain::WorldSpec>> FetchWorld(
    v1::PlannerService::StubInterface& stub, const std::string& model) {
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(30));
  v1::GetWorldRequest request;
  request.set_model(model);
  v1::GetWorldResponse response;
  const grpc::Status status = stub.GetWorld(&ctx, request, &response);
  if (!status.ok()) return wire::ToAbslStatus(status);
  const domain::WorldFileReader read =
      [&response](const std::string& name) -> absl::StatusOr<std::string> {
    if (name != response.map_name()) {
      return absl::NotFoundError(absl::StrCat("the server sent no file '", name.substr(0, 64), "'"));
    }
    return response.map_png();
  };
  absl::StatusOr<domain::WorldSpec> world = domain::ParseWorldSpec(response.world_json(), read);
  if (!world.ok()) {
    return absl::InvalidArgumentError(
        absl::StrCat("the world of ", response.model(), ": ", world.status().message()));
  }
  if (domain::WorldDigest(*world) != response.digest()) {
    return absl::InvalidArgumentError(absl::StrCat("the world of ", response.model(),
                                                   " does not match its digest"));
  }
  return std::make_shared<const domain::WorldSpec>(*std::move(world));
}

}  // namespace vts::client
