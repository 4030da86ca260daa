// Image rectification: a read engine fills a line buffer with source rows from the frame bank
// (AXI4 bursts); an output engine emits each rectified row, 1 pixel per clock, as soon as the
// source rows its LUT entries need are in the buffer. The bank is freed once its last row has
// been read. Only the rows the map reads are fetched.
//
// The map: with `rectifier.map = lut_ddr` (the default) each camera's LUT is a table in DDR that a
// LUT engine streams, one output row's entries at a time, into a FIFO of `rectifier.lut_fifo_rows`
// rows ahead of the output engine (it does not depend on the frame, so it runs ahead across
// images); `lut_bram` holds the tables on chip (no DDR traffic, their size in BRAM). An identity
// map (no calibration) is a plain copy and needs no table.
//
// Lanes: with `feature_extractor.count = 1` one lane serves the left then the right image of each
// frame; with two extractors, lane c serves camera c, and the lanes run side by side, each with its
// own line buffer, LUT FIFO and stream output. All engines share one AXI master (one HP port).
//
// RectifierBase is what the two output engines share: the read engine and the LUT engine of
// each lane, the tables derived from the maps, the line buffer's bookkeeping and the steps of a
// row's life (rectify it, release its source rows and LUT entries, close the image). The output
// engine is a subclass: Rectifier (rectifier.hpp) streams each row as AXI4-Stream transfers;
// RectifierCycle (rectifier_cycle.hpp), the check mode's cycle-level twin, drives the stream's
// signals cycle by cycle. make_rectifier() builds one of them.
#pragma once

#include <tlm_utils/simple_initiator_socket.h>

#include <deque>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <systemc>
#include <tlm>
#include <variant>
#include <vector>

#include "algorithm/rectify.hpp"
#include "common/address_map.hpp"
#include "common/axi.hpp"
#include "common/clock.hpp"
#include "common/clock_tick.hpp"
#include "common/stats.hpp"
#include "common/stream.hpp"
#include "common/stream_wires.hpp"
#include "common/tracer.hpp"
#include "frame_buffers/frame_buffers.hpp"
#include "io/frame_work.hpp"
#include "rectifier_config.hpp"

namespace binofeat::model {

// The LUT as stored in DDR: per output pixel, src_x and src_y as two's-complement fields of
// `lut_field_bits` bits each (the outside marker -1 included), packed little-endian into
// `lut_entry_bytes` bytes; row-major, one camera after the other.
int lut_field_bits(int width, int height, int frac_bits);
int lut_entry_bytes(int width, int height, int frac_bits);
std::vector<std::uint8_t> pack_lut(const RectifyMap& map);

class RectifierBase : public sc_core::sc_module {
  public:
    tlm_utils::simple_initiator_socket<RectifierBase> rect2ddr;
    // What lane `lane` sends to its extractor: AXI4-Stream transfers (Rectifier) or the
    // stream's signals (RectifierCycle).
    using StreamOutput = std::variant<StreamInitiatorSocket*, StreamWires*>;
    virtual StreamOutput output(int lane) = 0;

    int lanes() const { return static_cast<int>(lanes_.size()); }
    // What the worker threads expect of each camera frame (FrameWork::expected): a real map's
    // rows are then copied from its rectified image while every source row they need, as read
    // from DDR, equals the camera image it was worked out from (remap_row on the first that
    // differs, and from there on). The rows are the same either way; only the time to work
    // them out differs.
    void use_expected(ExpectedImages expected) { expected_ = std::move(expected); }
    // Where the map lives and what it costs: table size, DDR traffic, on-chip bits.
    nlohmann::ordered_json map_figures() const;

  protected:
    // The facts of the rest of the SoC: the image size, the cameras and the HP port it reads
    // through. Throws ParamError if the line buffer cannot hold the rows the maps need at once.
    RectifierBase(sc_core::sc_module_name name, const RectifierConfig& cfg, int width, int height,
                  int cameras, const AxiPort& port, const Clock& pl, const AddressMap& map,
                  FrameBuffers& buffers, const RectifyMap* maps[2], Stats& stats, Tracer& tracer);

    struct Job {
        int frame, camera, bank;
        std::uint64_t index;  // the lane's image count: its LUT rows start at index * height
        int loaded = 0;       // source rows below this have been read
        int evicted = 0;      // source rows below this have left the buffer
        ImageU8 source;       // the rows read so far (the line buffer's contents)
        // What the worker threads made of the camera's image (use_expected), asked for at the
        // image's first output row; dropped at the first source row that differs from it.
        std::shared_ptr<const ExpectedImage> expected;
        bool asked = false;
        int checked = 0;  // source rows below this equal the expected camera image's
    };
    struct Lane {
        std::deque<std::shared_ptr<Job>> jobs;
        std::uint64_t images = 0;                    // jobs created
        int used = 0;                                // rows in the line buffer
        std::uint64_t lut_loaded = 0, lut_used = 0;  // LUT rows fetched, consumed
        sc_core::sc_event changed;
        Stats::Level fill;  // the line buffer's
        Probe used_probe, line, frame;
    };

    // What the names of lane `lane`'s sockets and probes end with: "", or "_L" / "_R" with two.
    static std::string lane_suffix(int lane, int lanes) {
        return lanes == 1 ? "" : (lane ? "_R" : "_L");
    }
    // The next lane, with its line buffer's figures and probes (lane_suffix). A subclass adds
    // every lane before it starts any engine.
    void add_lane(const std::string& suffix);
    // Lane `lane`'s read engine and, with the map in DDR, its LUT engine. A subclass starts each
    // lane's, then that lane's output engine, lane after lane.
    void start_read_engines(int lane);
    Lane& lane(int l) { return *lanes_[static_cast<std::size_t>(l)]; }

    // A row's life in the output engine. It may start once its source rows are in the buffer
    // and its LUT entries in the LUT FIFO (a map in DDR), the latter possibly later.
    bool source_rows_loaded(const Job& job, int y) const;
    bool lut_row_loaded(const Lane& lane, const Job& job, int y) const;
    void count_lut_wait(std::uint64_t cycles);
    // The rectified row y of the job's image (width_ pixels).
    void rectify_row(Job& job, int y, std::uint8_t* row) const;
    // Row y has left: its LUT entries and the source rows no later row needs are freed.
    void row_sent(Lane& lane, Job& job, int y);
    // The image's last row has left at `end`: the rest of the buffer is freed, the stage is
    // recorded, the job leaves the lane.
    void image_sent(Lane& lane, Job& job, const sc_core::sc_time& start,
                    const sc_core::sc_time& end);

    const int width_, height_;
    const Clock& pl_;
    Stats& stats_;
    Tracer& tracer_;
    Activity& activity_;  // emitting pixels

  private:
    void compute_tables(int camera);
    void reader(int lane);
    void lut_reader(int lane);
    void reader_0() { reader(0); }
    void reader_1() { reader(1); }
    void lut_reader_0() { lut_reader(0); }
    void lut_reader_1() { lut_reader(1); }
    FrameBuffers::Pair pair(int lane, int k);
    int camera_of(int lane, std::uint64_t image) const;
    void evict(Lane& lane, Job& job, int below);
    void level(Lane& lane);
    // A row (or LUT row) read by engine `engine` (2 x lane: rows, + 1: LUT), the row's bursts
    // outstanding together; returns when the last one is back.
    void read_rows(std::uint64_t address, std::uint8_t* data, std::size_t bytes, unsigned engine);

    RectifierConfig cfg_;
    ExpectedImages expected_;
    int cameras_;
    AxiPort port_;
    AddressMap map_;
    FrameBuffers& buffers_;
    const RectifyMap* maps_[2];
    bool identity_[2] = {true, true};  // an identity map is a plain copy
    bool lut_in_ddr_ = false;          // a real map with rectifier.map = lut_ddr
    std::size_t lut_row_bytes_ = 0;
    std::vector<int> need_[2];       // last source row each output row needs (-1: none)
    std::vector<int> keep_from_[2];  // smallest source row output rows >= y still need
    int first_row_[2] = {0, 0}, last_row_[2] = {-1, -1};  // the source rows the map reads at all
    std::vector<std::unique_ptr<Lane>> lanes_;
    std::map<int, FrameBuffers::Pair> pairs_;  // lane 0 took them; lane 1 has not yet
    sc_core::sc_event pair_taken_;
    std::vector<std::uint8_t> lut_scratch_;
    AxiInFlight in_flight_;    // the bursts of all the read engines (one AXI master)
    Activity& read_activity_;  // fetching rows and LUT entries
};

// The rectifier with its transaction-level output engine (Rectifier), or with `twin_clock` (the
// check mode) its cycle-level twin (RectifierCycle) stepped by that clock. The parameters are
// Rectifier's.
std::unique_ptr<RectifierBase> make_rectifier(
    sc_core::sc_module_name name, const RectifierConfig& cfg, int width, int height, int cameras,
    int lanes, const AxiPort& port, const Clock& pl, const AddressMap& map, FrameBuffers& buffers,
    const RectifyMap* maps[2], Stats& stats, Tracer& tracer, const ClockTick* twin_clock);

}  // namespace binofeat::model
