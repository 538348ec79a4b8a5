// The test doubles of tests/testing keep the contracts of the interfaces they stand in for, so
// that the planner and filter tests built on them test the real rules.
#include <memory>

#include "tests/testing/corridor.h"
#include "tests/testing/domain_conformance.h"
#include "tests/testing/observation_model_conformance.h"
#include "tests/testing/scripted_domain.h"

namespace vts::testing {

// Two actions from 0: one ends with +1, the other moves on to 2 and back.
struct ScriptedCase {
  static std::unique_ptr<const domain::Domain> Make() {
    return std::make_unique<ScriptedDomain>(
        std::vector<std::vector<ScriptedMove>>{
            {{1, 1.0f, true}, {2, -1.0f, false}}, {{1}, {1}}, {{0}, {2, 0.5f, false}}},
        std::vector<double>{0.0, 0.0, 3.0});
  }
};

INSTANTIATE_TYPED_TEST_SUITE_P(Corridor, DomainConformance, DefaultConstructed<Corridor>);
INSTANTIATE_TYPED_TEST_SUITE_P(Scripted, DomainConformance, ScriptedCase);
using CorridorModelCase = DefaultModelCase<CorridorModel, Corridor>;
INSTANTIATE_TYPED_TEST_SUITE_P(CorridorModel, ObservationModelConformance, CorridorModelCase);

}  // namespace vts::testing
