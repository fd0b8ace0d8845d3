// meta.yaml's `truth:` block: everything the simulator used that the user is not told.
#pragma once

#include <ostream>

#include "pointwise_lio/sim/simulator.hpp"

namespace pointwise_lio::sim::detail {

void writeTruthYaml(std::ostream& out, const Recording& rec);

}  // namespace pointwise_lio::sim::detail
