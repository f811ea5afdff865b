#pragma once
// JSON <-> Result (schemas/result.schema.json). Non-finite numbers never
// appear in a result: an estimate that cannot be formed is left out, and the
// writer throws if asked to emit NaN or infinity (garbage must not look like
// data).

#include <nlohmann/json.hpp>

#include "common/result.h"

namespace rheo {

nlohmann::json result_to_json(const Result& r);
// Throws std::invalid_argument with a one-line reason on a malformed result.
Result result_from_json(const nlohmann::json& j);

}  // namespace rheo
