// What every verilated block's adapter does the same way (match_executor_verilated.cpp,
// feature_extractor_verilated.cpp): owns Verilator's context and the model, resets it for three
// clocks, gives it its rising edges, and traces its signals into a VCD with times in ps.
// Included only where Verilator's headers are.
#pragma once

#include <verilated.h>
#include <verilated_vcd_c.h>

#include <cstdint>
#include <memory>
#include <string>

namespace binofeat::model {

template <typename Model>
class VerilatedClock {
  public:
    explicit VerilatedClock(const char* name) : context_(std::make_unique<VerilatedContext>()) {
        context_->traceEverOn(true);
        model_ = std::make_unique<Model>(context_.get(), name);
        model_->reset = 1;
        for (int i = 0; i < 3; ++i) {
            model_->clock = 0;
            model_->eval();
            model_->clock = 1;
            model_->eval();
        }
        model_->reset = 0;
        model_->clock = 0;
        model_->eval();
    }
    ~VerilatedClock() {
        if (vcd_) vcd_->close();
        model_->final();
    }
    VerilatedClock(const VerilatedClock&) = delete;
    VerilatedClock& operator=(const VerilatedClock&) = delete;

    Model& model() { return *model_; }
    // The combinational outputs of the inputs just set (clock low).
    void settle() {
        model_->clock = 0;
        model_->eval();
    }
    // The rising edge: the registers take the inputs of the last settle.
    void edge() {
        model_->clock = 1;
        model_->eval();
        model_->clock = 0;
    }
    void trace(const std::string& vcd_path) {
        vcd_ = std::make_unique<VerilatedVcdC>();
        model_->trace(vcd_.get(), 99);
        vcd_->set_time_unit("1ps");
        vcd_->set_time_resolution("1ps");
        vcd_->open(vcd_path.c_str());
    }
    void dump(std::uint64_t ps) {
        if (vcd_) vcd_->dump(ps);
    }

  private:
    std::unique_ptr<VerilatedContext> context_;
    std::unique_ptr<Model> model_;
    std::unique_ptr<VerilatedVcdC> vcd_;
};

}  // namespace binofeat::model
