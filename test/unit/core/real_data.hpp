// The real recordings of the shared data folder for the core tests: the lookup of
// test/common/real_data.hpp (beside the checkout, then PWLIO_SHARED; a missing clip fails in CI)
// under the core tests' namespace.
#pragma once

#include "../../common/real_data.hpp"

namespace pointwise_lio::core::test {

using pointwise_lio::test::readCsv;
using pointwise_lio::test::realDataDir;

}  // namespace pointwise_lio::core::test
