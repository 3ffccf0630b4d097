// Numbers in the JSON documents: JSON has no NaN or infinity.
#pragma once
#include <cmath>
#include <string>
#include <nlohmann/json.hpp>

namespace glp {

/// Sets obj[key] = v, or null with `key` listed in obj["nonfinite"].
inline void putNumber(nlohmann::json& obj, const std::string& key, double v) {
  if (std::isfinite(v)) {
    obj[key] = v;
  } else {
    obj[key] = nullptr;
    if (!obj.contains("nonfinite")) obj["nonfinite"] = nlohmann::json::array();
    obj["nonfinite"].push_back(key);
  }
}

}  // namespace glp
