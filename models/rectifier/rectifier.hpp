// Image rectification: a read engine fills a line buffer with source rows from the frame bank
// (AXI4 bursts); an output engine emits each rectified row, 1 pixel per clock, as soon as the
// source rows its LUT entries need are in the buffer. The bank is freed once its last row has
// been read. Only the rows the map reads are fetched.
//
// The map: with `rect.map = lut_ddr` (the default) each camera's LUT is a table in DDR that a
// LUT engine streams, one output row's entries at a time, into a FIFO of `rect.lut_fifo_rows`
// rows ahead of the output engine (it does not depend on the frame, so it runs ahead across
// images); `lut_bram` holds the tables on chip (no DDR traffic, their size in BRAM). An identity
// map (no calibration) is a plain copy and needs no table.
//
// Lanes: with `fe.count = 1` one lane serves the left then the right image of each frame; with
// two extractors, lane c serves camera c, and the lanes run side by side, each with its own line
// buffer, LUT FIFO and stream output. All engines share one AXI master (one HP port).
#pragma once

#include <tlm_utils/simple_initiator_socket.h>

#include <deque>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <systemc>
#include <tlm>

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
#include "rectifier_config.hpp"

namespace binofeat::model {

// The LUT as stored in DDR: per output pixel, src_x and src_y as two's-complement fields of
// `lut_field_bits` bits each (the outside marker -1 included), packed little-endian into
// `lut_entry_bytes` bytes; row-major, one camera after the other.
int lut_field_bits(int width, int height, int frac_bits);
int lut_entry_bytes(int width, int height, int frac_bits);
std::vector<std::uint8_t> pack_lut(const RectifyMap& map);

class Rectifier : public sc_core::sc_module {
  public:
    tlm_utils::simple_initiator_socket<Rectifier> rect2ddr;
    // One AXI4-Stream output per lane.
    StreamInitiatorSocket& rect2fe(int lane) {
        return *lanes_[static_cast<std::size_t>(lane)]->out;
    }

    // With `clock` (check mode), the output engines are cycle-level twins driving signals
    // (stream_wires(lane)) instead of transactions.
    // The facts of the rest of the SoC: the image size, the cameras, the lanes (one per
    // feature extractor, feature_extractor.count) and the HP port it reads through.
    Rectifier(sc_core::sc_module_name name, const RectifierConfig& cfg, int width, int height,
              int cameras, int lanes, const AxiPort& port, const Clock& pl, const AddressMap& map,
              FrameBuffers& buffers, const RectifyMap* maps[2], Stats& stats, Tracer& tracer,
              const ClockTick* clock = nullptr);
    StreamWires& stream_wires(int lane) { return *lanes_[static_cast<std::size_t>(lane)]->wires; }
    int lanes() const { return static_cast<int>(lanes_.size()); }
    // Whether the maps are read from DDR (a real calibration with rect.map = lut_ddr).
    bool lut_in_ddr() const { return lut_in_ddr_; }
    // Where the map lives and what it costs: table size, DDR traffic, on-chip bits.
    nlohmann::ordered_json map_figures() const;

  private:
    struct Job {
        int frame, camera, bank;
        std::uint64_t index;  // the lane's image count: its LUT rows start at index * height
        int loaded = 0;       // source rows below this have been read
        int evicted = 0;      // source rows below this have left the buffer
        ImageU8 source;       // the rows read so far (the line buffer's contents)
    };
    struct Lane {
        std::unique_ptr<StreamInitiatorSocket> out;
        std::deque<std::shared_ptr<Job>> jobs;
        std::uint64_t images = 0;                    // jobs created
        int used = 0;                                // rows in the line buffer
        std::uint64_t lut_loaded = 0, lut_used = 0;  // LUT rows fetched, consumed
        sc_core::sc_event changed;
        Stats::Level fill;  // the line buffer's
        Probe used_probe, line, frame;
        // The cycle-level output engine (check mode).
        std::unique_ptr<StreamWires> wires;
        std::shared_ptr<Job> job;
        int y = 0, x = 0;
        bool emitting = false;
        bool lut_waiting = false;  // the row's source rows are there, its LUT entries not yet
        std::uint64_t offered = 0, image_start = 0, lut_from = 0;
        std::vector<std::uint8_t> row;
        Probe valid, ready;
    };
    void reader(int lane);
    void writer(int lane);
    void lut_reader(int lane);
    void reader_0() { reader(0); }
    void reader_1() { reader(1); }
    void writer_0() { writer(0); }
    void writer_1() { writer(1); }
    void lut_reader_0() { lut_reader(0); }
    void lut_reader_1() { lut_reader(1); }
    void emit(int lane);  // models/cycle/rectifier_emit.cpp
    void emit_0() { emit(0); }
    void emit_1() { emit(1); }
    bool row_ready(const Lane& lane) const;
    void start_row(Lane& lane, std::uint64_t cycle);
    FrameBuffers::Pair pair(int lane, int k);
    int camera_of(int lane, std::uint64_t image) const;
    void evict(Lane& lane, Job& job, int below);
    void level(Lane& lane);
    // A row (or LUT row) read by engine `engine` (2 x lane: rows, + 1: LUT), the row's bursts
    // outstanding together; returns when the last one is back.
    void read_rows(std::uint64_t address, std::uint8_t* data, std::size_t bytes, unsigned engine);

    RectifierConfig cfg_;
    int width_, height_, cameras_;
    AxiPort port_;
    const Clock& pl_;
    AddressMap map_;
    FrameBuffers& buffers_;
    const RectifyMap* maps_[2];
    bool identity_[2] = {true, true};  // an identity map is a plain copy
    bool lut_in_ddr_ = false;
    std::size_t lut_row_bytes_ = 0;
    std::vector<int> need_[2];       // last source row each output row needs (-1: none)
    std::vector<int> keep_from_[2];  // smallest source row output rows >= y still need
    int first_row_[2] = {0, 0}, last_row_[2] = {-1, -1};  // the source rows the map reads at all
    Stats& stats_;
    std::vector<std::unique_ptr<Lane>> lanes_;
    std::map<int, FrameBuffers::Pair> pairs_;  // lane 0 took them; lane 1 has not yet
    sc_core::sc_event pair_taken_;
    std::vector<std::uint8_t> lut_scratch_;
    const ClockTick* clock_ = nullptr;
    AxiInFlight in_flight_;    // the bursts of all the read engines (one AXI master)
    Activity& activity_;       // emitting pixels
    Activity& read_activity_;  // fetching rows and LUT entries
};

}  // namespace binofeat::model
