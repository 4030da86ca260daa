// A build without Verilator has no verilated match executor (the configuration check says so
// before any is asked for).
#include "match_executor/match_executor_verilated.hpp"

namespace binofeat::model {

std::unique_ptr<VerilatedMatchExecutor> make_verilated_match_executor(
    const VerilatedMatchParameters&) {
    return nullptr;
}

}  // namespace binofeat::model
