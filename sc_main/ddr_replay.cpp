// binofeat-ddr-replay TRACE.csv [--config FILE]... [--set key=value]...: plays a trace that
// binofeat-sim --ddr-trace wrote (ddr_trace.hpp, docs/formats.md) back into the model's own DDR
// (make_ddr, the run's ddr.* parameters and PL clock: --config the run's config.cfg) and checks
// that the model gives every request the response time the trace recorded. That proves the
// trace complete and self-consistent: the requests alone, at their times and on their ports,
// decide every response, as a DRAM simulator replaying the trace would need.
//
// A stub master per port (S_AXI_HP0..3 and cpu, bound in the SoC's order, which is the ports'
// priority) issues each request at its recorded time, in its recorded delta cycle of that time
// step (same-cycle requests form one arbitration round or several by it, arbitration.hpp), with
// its AXI ID, from a process of its own, so that requests overlap as they did in the run. A
// request the run had not answered when it ended is replayed, and not checked.
//
// Exit status: 0 every response at its recorded time; 1 a response differs (the first one, in
// the trace's order, is named); 2 bad input or configuration.
#include <tlm_utils/simple_initiator_socket.h>

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <systemc>
#include <tlm>
#include <vector>

#include "cli.hpp"
#include "common/axi.hpp"
#include "common/clock.hpp"
#include "ddr/ddr.hpp"
#include "ddr_trace.hpp"
#include "io/files.hpp"
#include "options.hpp"

namespace binofeat::sim {
namespace {

constexpr const char* kReplayProgram = "binofeat-ddr-replay";
constexpr int kExitDiffers = 1;

const char* kReplayUsage =
    "usage: binofeat-ddr-replay TRACE.csv [--config FILE]... [--set key=value]...\n"
    "       binofeat-ddr-replay --help\n"
    "Plays a binofeat-sim --ddr-trace CSV back into the model's DDR (the ddr.* parameters and\n"
    "soc.pl_clock_mhz of the run: give its config.cfg) with a stub master per port, each request\n"
    "at its recorded time, and checks every response time against the one recorded.\n"
    "Options:\n"
    "  --config FILE        a file of 'key = value' lines (the run's config.cfg); several apply\n"
    "                       in the order given\n"
    "  --set key=value      one parameter (binofeat-sim --list-params); every --set applies\n"
    "                       after every --config\n"
    "  --help, -h           this text; exit 0\n"
    "Exit status: 0 every response at its recorded time (\"N transactions replayed, every\n"
    "response at its recorded time\"); 1 a response differs (the first difference is printed);\n"
    "2 bad input or configuration (the trace unreadable or malformed, an unknown parameter).\n";

// The SoC's ports in the order sc_main/soc.cpp binds them: their priority (docs/ddr.md).
const char* const kPortNames[] = {"S_AXI_HP0", "S_AXI_HP1", "S_AXI_HP2", "S_AXI_HP3", "cpu"};
const char* const kPortMasters[] = {"capture_L", "capture_R", "rectifier", "dma", "arm"};
constexpr int kPorts = 5;

// One row of the trace.
struct Row {
    std::uint64_t line = 0;  // in the file, from 1 (the header)
    std::uint64_t cycle = 0, time_ps = 0, delta = 0;
    int port = 0;  // in kPortNames
    bool has_id = false;
    unsigned id = 0;
    bool write = false;
    std::uint64_t address = 0;
    unsigned bytes = 0;
    bool answered = false;  // the run gave it a response
    std::uint64_t response_cycle = 0, response_ps = 0;
};

// A whole unsigned number in `text` (decimal, or hexadecimal after 0x); false if it is not one.
bool whole(const std::string& text, std::uint64_t& value, bool hex = false) {
    const std::string digits = hex ? text.substr(text.rfind("0x", 0) == 0 ? 2 : text.size()) : text;
    if (digits.empty() || digits.size() > (hex ? 16u : 19u) ||
        digits.find_first_not_of(hex ? "0123456789abcdefABCDEF" : "0123456789") !=
            std::string::npos)
        return false;
    value = std::strtoull(digits.c_str(), nullptr, hex ? 16 : 10);
    return true;
}

// The trace's rows in order, checked: the header, eleven fields a row, a known port, times that
// never go back, each cycle the PL edge at or after its time.
class TraceReader {
  public:
    TraceReader(const std::string& path, std::uint64_t period_ps)
        : path_(path), period_(period_ps) {
        in_.open(path, std::ios::binary);
        if (!in_) throw InputError("cannot read trace '" + path + "'");
        std::string header;
        if (!std::getline(in_, header) || header != kDdrTraceHeader)
            throw InputError(path + ":1: not a binofeat-sim --ddr-trace CSV (the header is not '" +
                             kDdrTraceHeader + "')");
        line_ = 1;
    }
    // The next row; false at the end of the file.
    bool next(Row& row) {
        std::string text;
        if (!std::getline(in_, text)) return false;
        ++line_;
        row = parse(text);
        if (row.time_ps < last_time_ps_)
            bad("its time_ps goes back from " + std::to_string(last_time_ps_));
        last_time_ps_ = row.time_ps;
        return true;
    }
    const std::string& path() const { return path_; }

  private:
    [[noreturn]] void bad(const std::string& why) const {
        throw InputError(path_ + ":" + std::to_string(line_) + ": " + why);
    }
    Row parse(const std::string& text) const {
        std::vector<std::string> field;
        std::stringstream cells(text);
        for (std::string cell; std::getline(cells, cell, ',');) field.push_back(cell);
        if (!text.empty() && text.back() == ',') field.emplace_back();
        if (field.size() != 11) bad("not 11 comma-separated fields");
        Row row;
        row.line = line_;
        std::uint64_t number = 0;
        if (!whole(field[0], row.cycle) || !whole(field[1], row.time_ps) ||
            !whole(field[2], row.delta))
            bad("cycle, time_ps and delta are not whole numbers");
        const auto port = std::find(std::begin(kPortNames), std::end(kPortNames), field[3]);
        if (port == std::end(kPortNames)) bad("unknown port '" + field[3] + "'");
        row.port = static_cast<int>(port - std::begin(kPortNames));
        row.has_id = !field[5].empty();
        if (row.has_id && !(whole(field[5], number) && number <= 0xffffffffu)) bad("bad id");
        row.id = static_cast<unsigned>(number);
        if (field[6] != "read" && field[6] != "write") bad("command is neither read nor write");
        row.write = field[6] == "write";
        if (!whole(field[7], row.address, true)) bad("address is not 0x and hex digits");
        if (!whole(field[8], number) || number == 0 || number > 1u << 20) bad("bad bytes");
        row.bytes = static_cast<unsigned>(number);
        row.answered = !field[9].empty() || !field[10].empty();
        if (row.answered &&
            !(whole(field[9], row.response_cycle) && whole(field[10], row.response_ps)))
            bad("response_cycle and response_ps are not both whole numbers or both empty");
        if (row.cycle != (row.time_ps + period_ - 1) / period_)
            bad("cycle " + field[0] + " is not the PL edge at or after time_ps " + field[1] +
                " (the run's soc.pl_clock_mhz: give its config.cfg)");
        return row;
    }

    std::string path_;
    std::uint64_t period_;
    std::ifstream in_;
    std::uint64_t line_ = 0, last_time_ps_ = 0;
};

// The memory a trace's addresses need, region by region (docs/ddr.md, the address map).
model::AddressMap covering(const std::string& path, std::uint64_t period_ps, std::uint64_t& rows) {
    using model::AddressMap;
    std::uint64_t frames = 0, results = 0, luts = 0;
    TraceReader reader(path, period_ps);
    rows = 0;
    for (Row row; reader.next(row); ++rows) {
        const std::uint64_t end = row.address + row.bytes;
        if (row.address >= AddressMap::kLutBase) {
            luts = std::max(luts, end - AddressMap::kLutBase);
        } else if (row.address >= AddressMap::kResultBase) {
            results = std::max(results, end - AddressMap::kResultBase);
        } else {
            frames = std::max(frames, end);
        }
    }
    AddressMap map;
    map.banks = 1;  // frames_bytes() = 2 x frame_bytes
    map.frame_bytes = (frames + 1) / 2;
    map.result_bytes = results;
    map.lut_bytes = (luts + 1) / 2;
    return map;
}

// What the replay found: the first difference in the trace's order.
struct Outcome {
    std::uint64_t replayed = 0, unanswered = 0;
    std::optional<Row> first;  // the row that differs first
    std::string difference;
    void differs(const Row& row, const std::string& what) {
        if (first && first->line <= row.line) return;
        first = row;
        difference = what;
    }
};

std::string describe(const Row& row) {
    char text[160];
    std::snprintf(text, sizeof text, "%s %s 0x%08" PRIx64 " (%u bytes at cycle %" PRIu64 ")",
                  kPortNames[row.port], row.write ? "write" : "read", row.address, row.bytes,
                  row.cycle);
    return text;
}

// A stub AXI master on one port: each request it is given goes out at its time and delta from
// a worker process of its own (a worker takes the next request once its call has returned).
class StubMaster : public sc_core::sc_module {
  public:
    tlm_utils::simple_initiator_socket<StubMaster> socket{"socket"};

    StubMaster(sc_core::sc_module_name name, unsigned beat_bytes, std::uint64_t period_ps,
               Outcome& outcome)
        : sc_module(name), beat_bytes_(beat_bytes), period_ps_(period_ps), outcome_(outcome) {}

    // Before the row's time (or, for time 0, before the simulation starts).
    void issue(const Row& row) {
        Worker* worker = nullptr;
        if (idle_.empty()) {
            workers_.push_back(std::make_unique<Worker>());
            worker = workers_.back().get();
            sc_core::sc_spawn_options options;
            sc_core::sc_spawn([this, worker] { work(*worker); }, nullptr, &options);
        } else {
            worker = idle_.back();
            idle_.pop_back();
        }
        worker->row = row;
        const sc_core::sc_time at = model::ps_time(row.time_ps), now = sc_core::sc_time_stamp();
        worker->at_once = at == now;  // time 0, before the simulation
        if (!worker->at_once) worker->start.notify(at - now);
    }

  private:
    struct Worker {
        Row row;
        bool at_once = false;
        sc_core::sc_event start;
        tlm::tlm_generic_payload payload;
        std::vector<std::uint8_t> data;
    };

    void work(Worker& w) {
        while (true) {
            if (!w.at_once) sc_core::wait(w.start);  // wakes in the time step's first delta
            w.at_once = false;
            for (std::uint64_t d = 0; d < w.row.delta; ++d) sc_core::wait(sc_core::SC_ZERO_TIME);
            if (sc_core::sc_delta_count_at_current_time() != w.row.delta) {
                outcome_.differs(w.row, "could not be issued in delta " +
                                            std::to_string(w.row.delta) + " of its time step");
            }
            transact(w);
            idle_.push_back(&w);
        }
    }

    void transact(Worker& w) {
        const Row& row = w.row;
        w.data.assign(row.bytes, 0);
        tlm::tlm_generic_payload& p = w.payload;
        p.set_command(row.write ? tlm::TLM_WRITE_COMMAND : tlm::TLM_READ_COMMAND);
        p.set_address(row.address);
        p.set_data_ptr(w.data.data());
        p.set_data_length(row.bytes);
        p.set_streaming_width(row.bytes);
        p.set_byte_enable_ptr(nullptr);
        p.set_byte_enable_length(0);
        p.set_dmi_allowed(false);
        p.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
        model::AxiTiming timing;
        p.set_extension(&timing);
        model::AxiAttributes attributes;
        attributes.id = row.id;
        attributes.beat_bytes = beat_bytes_;
        attributes.beats = static_cast<unsigned>(
            (row.address % beat_bytes_ + row.bytes + beat_bytes_ - 1) / beat_bytes_);
        if (row.has_id) p.set_extension(&attributes);
        sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
        socket->b_transport(p, delay);
        p.clear_extension(&timing);
        if (row.has_id) p.clear_extension(&attributes);
        ++outcome_.replayed;
        if (!p.is_response_ok()) {
            outcome_.differs(row, "the model answers " + p.get_response_string());
            return;
        }
        const sc_core::sc_time response = sc_core::sc_time_stamp() + delay;
        if (!row.answered) {
            ++outcome_.unanswered;
            return;
        }
        if (response.value() != model::ps_time(row.response_ps).value()) {
            const std::uint64_t ps = response.value(), cycle = ps / period_ps_;
            outcome_.differs(row, "the model responds at cycle " + std::to_string(cycle) + " (" +
                                      std::to_string(ps) + " ps), the trace says cycle " +
                                      std::to_string(row.response_cycle) + " (" +
                                      std::to_string(row.response_ps) + " ps)");
        }
    }

    unsigned beat_bytes_;
    std::uint64_t period_ps_;
    Outcome& outcome_;
    std::vector<std::unique_ptr<Worker>> workers_;
    std::vector<Worker*> idle_;
};

// The replay: the model's DDR, a stub master per port, and the process that hands each row to
// its port's master just before its time.
class Replay : public sc_core::sc_module {
  public:
    Replay(sc_core::sc_module_name name, const model::SocConfig& config, const std::string& path,
           Outcome& outcome)
        : sc_module(name),
          pl_(config.pl_clock_mhz),
          stats_(pl_.period()),
          reader_(path, pl_.period().value()) {
        ddr_ = model::make_ddr("ddr", pl_, config.ddr, covering(path, pl_.period().value(), rows_),
                               stats_, tracer_);
        for (int port = 0; port < kPorts; ++port) {
            ddr_->add_port(kPortNames[port], kPortMasters[port]);
            masters_.push_back(std::make_unique<StubMaster>(
                kPortNames[port], static_cast<unsigned>(config.ddr.beat_bytes),
                pl_.period().value(), outcome));
            masters_.back()->socket.bind(ddr_->axi);
        }
        // The rows at time 0 go out from the simulation's first delta on.
        have_ = reader_.next(next_);
        while (have_ && next_.time_ps == 0) {
            masters_[static_cast<std::size_t>(next_.port)]->issue(next_);
            have_ = reader_.next(next_);
        }
        SC_HAS_PROCESS(Replay);
        SC_THREAD(dispatch);
    }
    std::uint64_t rows() const { return rows_; }
    // What went wrong reading the trace during the simulation ("" nothing).
    const std::string& error() const { return error_; }

  private:
    void dispatch() {
        try {
            while (have_) {
                // One picosecond before the row's time, so that its worker wakes in the time
                // step's first delta, as a process in the run did.
                const sc_core::sc_time before = model::ps_time(next_.time_ps - 1);
                const sc_core::sc_time now = sc_core::sc_time_stamp();
                if (before > now) sc_core::wait(before - now);
                const std::uint64_t time_ps = next_.time_ps;
                while (have_ && next_.time_ps == time_ps) {
                    masters_[static_cast<std::size_t>(next_.port)]->issue(next_);
                    have_ = reader_.next(next_);
                }
            }
        } catch (const std::exception& e) {
            error_ = e.what();
            sc_core::sc_stop();
        }
    }

    model::Clock pl_;
    model::Stats stats_;
    model::Tracer tracer_;
    TraceReader reader_;
    std::uint64_t rows_ = 0;
    std::unique_ptr<model::Ddr> ddr_;
    std::vector<std::unique_ptr<StubMaster>> masters_;
    Row next_;
    bool have_ = false;
    std::string error_;
};

// The trace's path and the parameters, from the command line; false after --help.
bool read_command_line(int argc, char** argv, RunSpec& spec, std::string& trace) {
    std::vector<std::string> configs, sets;
    cli::Args args(argc, argv);
    while (!args.done()) {
        const std::string option = args.next_option();
        if (option == "--help" || option == "-h") {
            std::fputs(kReplayUsage, stdout);
            return false;
        } else if (option == "--config") {
            configs.push_back(args.value(option));
        } else if (option == "--set") {
            sets.push_back(args.value(option));
        } else if (option.rfind("-", 0) == 0 || !trace.empty()) {
            throw ParamError("unknown option '" + option + "' (see --help)");
        } else {
            trace = option;
        }
    }
    if (trace.empty()) throw ParamError("no trace given (see --help)");
    for (const std::string& file : configs) spec.parameters.load_file(file);
    for (const std::string& assignment : sets) spec.parameters.set_assignment(assignment);
    model::validate(spec.configuration);
    return true;
}

int replay(int argc, char** argv) {
    RunSpec spec;
    std::string trace;
    if (!read_command_line(argc, argv, spec, trace)) return 0;
    Outcome outcome;
    sc_core::sc_report_handler::set_actions("/IEEE_Std_1666/deprecated", sc_core::SC_DO_NOTHING);
    Replay bench("replay", spec.configuration, trace, outcome);
    sc_core::sc_start();
    if (!bench.error().empty()) throw InputError(bench.error());
    if (!outcome.first && outcome.replayed != bench.rows()) {
        std::printf("%s: %" PRIu64 " of its %" PRIu64 " requests never returned from the model\n",
                    trace.c_str(), bench.rows() - outcome.replayed, bench.rows());
        return kExitDiffers;
    }
    if (outcome.first) {
        std::printf("%s:%" PRIu64 ": %s: %s\n", trace.c_str(), outcome.first->line,
                    describe(*outcome.first).c_str(), outcome.difference.c_str());
        std::fprintf(stderr, "%s: %s: a response differs from the trace (line %" PRIu64 ")\n",
                     kReplayProgram, trace.c_str(), outcome.first->line);
        return kExitDiffers;
    }
    std::printf("%" PRIu64 " transactions replayed, every response at its recorded time",
                bench.rows());
    if (outcome.unanswered > 0)
        std::printf(" (%" PRIu64 " the run had not answered when it ended: replayed, not checked)",
                    outcome.unanswered);
    std::printf("\n");
    return 0;
}

}  // namespace
}  // namespace binofeat::sim

int sc_main(int argc, char** argv) {
    try {
        return binofeat::sim::replay(argc, argv);
    } catch (const std::exception& e) {
        return binofeat::cli::fail(binofeat::sim::kReplayProgram, e.what());
    }
}

// As binofeat-sim: the kernel's banner off before the kernel is made.
int main(int argc, char** argv) {
    setenv("SYSTEMC_DISABLE_COPYRIGHT_MESSAGE", "1", 0);
    return sc_core::sc_elab_and_sim(argc, argv);
}
