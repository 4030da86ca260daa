// What a block's configuration header registers into, declared for it: the parameter table
// (src/io/params.hpp) and the figure registry (models/common/figures.hpp).
#pragma once

namespace binofeat {
class ParamTable;
}
namespace binofeat::model {
class FigureRegistry;
}
