// The reference evaluator as a Backend: the same equation in another precision,
// compared against the double truth like any other evaluator. "reference-float"
// shows what a correct float implementation of §2.14.1 gets.
#pragma once
#include <memory>
#include <vector>
#include "backend.hpp"

namespace glp {

std::vector<std::unique_ptr<Backend>> makeReferenceBackends();

}  // namespace glp
