// The algorithm's parameters (algorithm/feature.hpp) as described parameters: their --set names,
// ranges and meanings, and the checks of their combination.
#pragma once

#include <string>

#include "algorithm/feature.hpp"
#include "io/params.hpp"

namespace binofeat {

// Binds every algorithm parameter to `table` under the names used by --set.
void register_params(ParamTable& table, AlgoParams& p, std::string& datapath_text);
// Checks the combination of values; throws ParamError naming the problem.
void validate(const AlgoParams& p, int width, int height);

}  // namespace binofeat
