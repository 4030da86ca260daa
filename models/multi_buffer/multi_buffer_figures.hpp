// The multi buffer's own figures in stats.json (models/common/figures.hpp). The multi buffer has
// no parameters of its own: its section size is algo.max_records.
#pragma once

namespace binofeat::model {

class FigureRegistry;

void register_multi_buffer_figures(FigureRegistry& registry);

}  // namespace binofeat::model
