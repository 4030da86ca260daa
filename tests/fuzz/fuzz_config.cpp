// libFuzzer target: a config file ("key = value" lines) through the simulator's parameter table
// (ParamTable::load_file with every SoC parameter, then model::validate and the writers). Any
// bad text must end in a ParamError; anything else escaping, or a sanitizer report, is a bug.

#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_scratch.hpp"
#include "io/params.hpp"
#include "soc_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace binofeat;
    const std::string path = fuzz::scratch_file(data, size, "input.cfg");
    model::SocConfig config;
    ParamTable table;
    model::register_params(table, config);
    try {
        table.load_file(path);
        model::validate(config);
        (void)table.to_config();
        (void)table.to_json(2);
        (void)table.describe();
    } catch (const ParamError&) {
    }
    return 0;
}
