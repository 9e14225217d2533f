#pragma once
// The JSON documents of the tools and benchmarks, built with nlohmann-json
// (ordered_json: the keys stay in the order they are written).
#include <nlohmann/json.hpp>
#include <ostream>

namespace vsgrasp::report {

using Json = nlohmann::ordered_json;

// v rounded to a whole number, as a JSON integer; null when v is not finite.
Json whole_number(double v);

// j indented by two spaces and a final newline. Non-finite numbers are
// written as null, bytes that are not UTF-8 as U+FFFD.
void write_json(std::ostream& os, const Json& j);

}  // namespace vsgrasp::report
