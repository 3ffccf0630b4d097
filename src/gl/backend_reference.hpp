// The reference evaluator as a Backend: the same equation in another precision,
// compared against the double truth like any other evaluator. "reference-float"
// shows what a correct float implementation of §2.14.1 gets; "reference-long-double"
// (opt-in: name it in --backends) how far the double truth itself is from a wider one.
#pragma once
#include <memory>
#include <vector>
#include "core/backend.hpp"

namespace glp {

std::vector<std::unique_ptr<Backend>> makeReferenceBackends();

/// The reference evaluators that run only when named (reference-long-double).
std::vector<std::unique_ptr<Backend>> makeOptInReferenceBackends();

}  // namespace glp
