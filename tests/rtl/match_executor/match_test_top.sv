// The unit test's top: the RTL multi buffer and match executor wired as in the SoC (mb2me), with
// the multi buffer's write port (fe2mb), the registers and the Tx FIFO port outside.
module match_test_top #(
    parameter int CORES = 1,
    parameter int SECTION_RECORDS = 256,
    parameter int CORE_LATENCY = 2,
    parameter int CLEAR_CYCLES = 1,
    parameter bit RATIO_TEST = 1'b1,
    parameter bit LEFT_RIGHT_CHECK = 1'b1,
    localparam int COORDINATE_BITS = 10,
    localparam int RECORD_BITS = 128 + 2 * COORDINATE_BITS,
    localparam int COUNT_BITS = $clog2(SECTION_RECORDS + 1)
) (
    input logic clock,
    input logic reset,
    input logic binocular,
    input logic [31:0] hamming_threshold,
    input logic [31:0] parallel_tolerance,
    input logic [31:0] max_disparity,
    input logic [31:0] ratio_percent,
    input logic [31:0] left_right,
    input logic acquire_valid,
    input logic acquire_camera,
    input logic [3:0] acquire_frame,
    output logic acquire_ready,
    output logic [2:0] acquire_section,
    input logic write_valid,
    input logic [2:0] write_section,
    input logic [RECORD_BITS-1:0] write_record,
    input logic close_valid,
    input logic [2:0] close_section,
    output logic tx_valid,
    input logic tx_ready,
    output logic [63:0] tx_data,
    output logic tx_end_of_frame,
    output logic frame_take,
    output logic [2:0] fsm_state,
    output logic [COUNT_BITS-1:0] iteration_query,
    output logic [9:0] section_states
);
    logic frame_valid, frame_has_previous, release_previous, release_right;
    logic [2:0] frame_left_section, frame_right_section, frame_previous_section;
    logic [2:0] release_previous_section, release_right_section;
    logic [COUNT_BITS-1:0] frame_left_count, frame_right_count, frame_previous_count;
    logic rl_read_enable, rr_read_enable, rp_read_enable;
    logic [2:0] rl_read_section, rr_read_section, rp_read_section;
    logic [$clog2(SECTION_RECORDS)-1:0] rl_read_index, rr_read_index, rp_read_index;
    logic [RECORD_BITS-1:0] rl_read_record, rr_read_record, rp_read_record;
    /* verilator lint_off UNUSEDSIGNAL */
    logic [COUNT_BITS*5-1:0] section_counts;
    /* verilator lint_on UNUSEDSIGNAL */

    multi_buffer #(.SECTION_RECORDS(SECTION_RECORDS)) multi_buffer (.*);
    match_executor #(
        .CORES(CORES),
        .SECTION_RECORDS(SECTION_RECORDS),
        .CORE_LATENCY(CORE_LATENCY),
        .CLEAR_CYCLES(CLEAR_CYCLES),
        .RATIO_TEST(RATIO_TEST),
        .LEFT_RIGHT_CHECK(LEFT_RIGHT_CHECK)
    ) match_executor (.*);
endmodule
