// The feature extractor, one lane (the paper's Figures 2-3, docs/algorithm.md): SURF detection
// over 8 scales and BRIEF-128 description of the rectified pixel stream, one pixel per clock.
// Windows (a shift register of block-RAM lines + registers) and function modules:
//   integrator -> integral window 52x52 (51 lines) -> 8 Hessian cores -> det(H) window 3x3
//   (2 lines per scale) -> NMS + threshold -> key-point flag FIFO (2 lines of 1 bit + 2 bits)
//   integral window -> averaging filter 9x9 -> smoothed window 49x49 (48 lines) -> 128 compares
//   -> the record (descriptor, coordinate generator's x and y).
// Input: AXI-Stream-like, one 8-bit pixel per beat (s_tvalid; s_tready is always high), s_tuser
// on the first pixel of an image, raster order; idle cycles may come between any two beats.
// The coordinate generator counts the beats (s_tuser restarts it at (0, 0)); every part of the
// datapath moves its windows only on beats and is otherwise a fixed pipeline, so a key point at
// (x, y) is emitted exactly PIPELINE_CYCLES after the beat of pixel (x + 28, y + 28): the beat
// completes its 49x49 BRIEF window (stage c0 is the beat's cycle, the record is valid in c9).
//   c0 integral, line buffer, strips | c1 raw responses, box sums | c2 normalised responses
//   c3 omega x Dxy | c4 det(H) | c5 det(H) window | c6 NMS | c7 flag FIFO, smoothed window
//   c8 compares | c9 record_valid
// Output: record_valid for one cycle with the 148-bit record of docs/rtl.md (descriptor at
// [147:20], pair 0 at bit 147; x at [19:10]; y at [9:0]), in raster order; at most one record
// per beat.
`include "feature_extractor_brief_pattern.svh"
module feature_extractor #(
    parameter int WIDTH = 640,
    parameter int HEIGHT = 480,
    parameter int INTEGRAL_BITS = 28,
    parameter int INV_AREA_SHIFT = 24,
    parameter int RESPONSE_FRAC_BITS = 8,
    parameter int OMEGA_FRAC_BITS = 10,
    parameter int OMEGA_Q = 922,  // round(0.9 x 2^OMEGA_FRAC_BITS)
    parameter logic [128*24-1:0] BRIEF_PATTERN = `FEATURE_EXTRACTOR_BRIEF_PATTERN,
    // The co-simulation's observation port: record_scale and record_response carry each key
    // point's scale and det(H), which the record does not (they widen the flag FIFO; 0 in
    // synthesis, where the ports are constant 0).
    parameter bit OBSERVE = 1'b0,
    localparam int PIPELINE_CYCLES = 9,
    localparam int RECORD_BITS = 148
) (
    input logic clock,
    input logic reset,

    input  logic       s_tvalid,
    output logic       s_tready,
    input  logic [7:0] s_tdata,
    input  logic       s_tuser,
    /* verilator lint_off UNUSEDSIGNAL */
    input  logic       s_tlast,  // the coordinate generator counts WIDTH pixels per line
    /* verilator lint_on UNUSEDSIGNAL */

    // round(threshold x 2^(2 RESPONSE_FRAC_BITS)), det(H) units; sampled at an image's first
    // pixel (the beat with s_tuser): the previous image's last NMS decision came 2 W beats
    // before that image's end, so a new value never reaches it.
    input logic signed [63:0] threshold,

    output logic                   record_valid,
    output logic [RECORD_BITS-1:0] record,
    // The cycle after the image's last pixel reached the record stage: every record of the image
    // has been emitted, and the multi buffer's write port is free for the section's close.
    output logic                   image_done,
    output logic [2:0]             record_scale,  // with OBSERVE (above), with record_valid
    output logic signed [63:0]     record_response  // det(H), 2 RESPONSE_FRAC_BITS fraction bits
);
    localparam int SCALES = 8;
    localparam int WINDOW_ROWS = 52;
    localparam int DET_BITS = 2 * RESPONSE_FRAC_BITS + 20;
    localparam int SMOOTH_BITS = INTEGRAL_BITS < 15 ? INTEGRAL_BITS : 15;
    localparam int COLUMN_BITS = $clog2(WIDTH);
    localparam int ROW_BITS = $clog2(HEIGHT);
    localparam int STAGES = PIPELINE_CYCLES;  // c0..c8
    localparam int REACH = 28;  // the record's pixel is 28 columns and rows before the beat's

    assign s_tready = 1'b1;

    function automatic logic [COLUMN_BITS-1:0] next_column(input logic [COLUMN_BITS-1:0] x);
        next_column = x == COLUMN_BITS'(WIDTH - 1) ? '0 : x + 1'b1;
    endfunction

    // The coordinate generator and the beats down the pipeline (stage i: cycle ci of a beat).
    logic [COLUMN_BITS-1:0] column;  // of the next beat
    logic [ROW_BITS-1:0] row;
    logic beat[STAGES];
    logic [COLUMN_BITS-1:0] beat_x[STAGES];
    logic [ROW_BITS-1:0] beat_y[STAGES];
    assign beat[0] = s_tvalid;
    assign beat_x[0] = s_tuser ? '0 : column;
    assign beat_y[0] = s_tuser ? '0 : row;
    always_ff @(posedge clock) begin
        if (s_tvalid) begin
            column <= next_column(beat_x[0]);
            if (beat_x[0] != COLUMN_BITS'(WIDTH - 1)) row <= beat_y[0];
            else if (beat_y[0] != ROW_BITS'(HEIGHT - 1)) row <= beat_y[0] + 1'b1;
            else row <= '0;
        end
        for (int i = 1; i < STAGES; i++) begin
            beat[i] <= beat[i-1];
            beat_x[i] <= beat_x[i-1];
            beat_y[i] <= beat_y[i-1];
        end
        if (reset) begin
            column <= '0;
            row <= '0;
            for (int i = 1; i < STAGES; i++) beat[i] <= 1'b0;
        end
    end

    logic signed [63:0] image_threshold;
    always_ff @(posedge clock) begin
        if (s_tvalid && s_tuser) image_threshold <= threshold;
    end

    // c0: the integrator and the integral window's column (word k: integral row Y + 1 - k).
    logic [WINDOW_ROWS*INTEGRAL_BITS-1:0] integral_column;
    logic [INTEGRAL_BITS-1:0] integral;
    feature_extractor_line_buffer #(
        .DEPTH(WIDTH),
        .DATA_BITS(INTEGRAL_BITS),
        .ROWS(WINDOW_ROWS - 1)
    ) u_integral_lines (
        .clock(clock),
        .beat(beat[0]),
        .address(beat_x[0]),
        .next_address(next_column(beat_x[0])),
        .word(integral),
        .row_words(integral_column[WINDOW_ROWS*INTEGRAL_BITS-1:INTEGRAL_BITS])
    );
    assign integral_column[INTEGRAL_BITS-1:0] = integral;
    feature_extractor_integrator #(
        .INTEGRAL_BITS(INTEGRAL_BITS)
    ) u_integrator (
        .clock(clock),
        .beat(beat[0]),
        .first_column(beat_x[0] == '0),
        .first_row(beat_y[0] == '0),
        .pixel(s_tdata),
        .above(integral_column[INTEGRAL_BITS+:INTEGRAL_BITS]),
        .integral(integral)
    );

    // c0..c5: the Hessian cores.
    logic [SCALES*DET_BITS-1:0] det;
    for (genvar s = 0; s < SCALES; s++) begin : g_hessian
        feature_extractor_hessian_core #(
            .SCALE(s),
            .INTEGRAL_BITS(INTEGRAL_BITS),
            .INV_AREA_SHIFT(INV_AREA_SHIFT),
            .RESPONSE_FRAC_BITS(RESPONSE_FRAC_BITS),
            .OMEGA_FRAC_BITS(OMEGA_FRAC_BITS),
            .OMEGA_Q(OMEGA_Q),
            .DET_BITS(DET_BITS)
        ) u_core (
            .clock(clock),
            .beat(beat[0]),
            .column(integral_column),
            .align_beat(beat[5]),
            .det(det[s*DET_BITS+:DET_BITS])
        );
    end

    // c5..c7: the det(H) window, the NMS and the threshold.
    logic flag;  // c7: pixel (X - 26, Y - 26)
    /* verilator lint_off UNUSEDSIGNAL */  // without OBSERVE: constant 0, not used
    logic [2:0] flag_scale;
    logic signed [DET_BITS-1:0] flag_det;
    /* verilator lint_on UNUSEDSIGNAL */
    feature_extractor_nms #(
        .WIDTH(WIDTH),
        .HEIGHT(HEIGHT),
        .DET_BITS(DET_BITS),
        .OBSERVE(OBSERVE)
    ) u_nms (
        .clock(clock),
        .beat(beat[5]),
        .address(beat_x[5]),
        .next_address(next_column(beat_x[5])),
        .det(det),
        .threshold(image_threshold),
        .column(beat_x[6]),
        .row(beat_y[6]),
        .flag(flag),
        .scale(flag_scale),
        .det_at_scale(flag_det)
    );

    // c7: the key-point flag FIFO, 2 W + 2 beats of 1 bit (with OBSERVE, the flag, its scale and
    // det(H)): two lines and two registers.
    localparam int FLAG_BITS = OBSERVE ? 1 + 3 + DET_BITS : 1;
    logic [FLAG_BITS-1:0] flag_word;
    if (OBSERVE) begin : g_flag_observe
        assign flag_word = {flag_det, flag_scale, flag};
    end else begin : g_flag
        assign flag_word = flag;
    end
    /* verilator lint_off UNUSEDSIGNAL */
    logic [2*FLAG_BITS-1:0] flag_lines;  // line 0 is read only by line 1, inside the line buffer
    /* verilator lint_on UNUSEDSIGNAL */
    logic [FLAG_BITS-1:0] flag_columns[2];
    feature_extractor_line_buffer #(
        .DEPTH(WIDTH),
        .DATA_BITS(FLAG_BITS),
        .ROWS(2)
    ) u_flag_lines (
        .clock(clock),
        .beat(beat[7]),
        .address(beat_x[7]),
        .next_address(next_column(beat_x[7])),
        .word(flag_word),
        .row_words(flag_lines)
    );
    always_ff @(posedge clock) begin
        if (beat[7]) begin
            flag_columns[0] <= flag_lines[FLAG_BITS+:FLAG_BITS];
            flag_columns[1] <= flag_columns[0];
        end
    end
    logic key_point;  // c8: pixel (X - 28, Y - 28)
    /* verilator lint_off UNUSEDSIGNAL */
    logic [FLAG_BITS-1:0] key_point_word;
    /* verilator lint_on UNUSEDSIGNAL */
    always_ff @(posedge clock) key_point_word <= flag_columns[1];
    assign key_point = key_point_word[0];
    logic [2:0] observed_scale;
    logic signed [63:0] observed_response;
    if (OBSERVE) begin : g_observed
        logic signed [DET_BITS-1:0] observed_det;
        assign observed_det = key_point_word[FLAG_BITS-1-:DET_BITS];
        assign observed_scale = key_point_word[3:1];
        assign observed_response = 64'(observed_det);
    end else begin : g_not_observed
        assign observed_scale = '0;
        assign observed_response = '0;
    end

    // c0..c2: the averaging filter; c2..c7 its pipeline to the smoothed window.
    logic [SMOOTH_BITS-1:0] smoothed;  // c2
    logic [SMOOTH_BITS-1:0] smoothed_delayed[3:7];
    feature_extractor_averaging_filter #(
        .INTEGRAL_BITS(INTEGRAL_BITS),
        .COLUMN_BITS(COLUMN_BITS),
        .ROW_BITS(ROW_BITS)
    ) u_averaging_filter (
        .clock(clock),
        .beat(beat[0]),
        .row(beat_y[0]),
        .bottom(integral[SMOOTH_BITS-1:0]),
        .top(integral_column[9*INTEGRAL_BITS+:SMOOTH_BITS]),
        .column(beat_x[1]),
        .smoothed(smoothed)
    );
    always_ff @(posedge clock) begin
        smoothed_delayed[3] <= smoothed;
        for (int i = 4; i <= 7; i++) smoothed_delayed[i] <= smoothed_delayed[i-1];
    end

    // c7..c8: the smoothed window and the compares.
    logic [127:0] descriptor;
    feature_extractor_brief #(
        .WIDTH(WIDTH),
        .SMOOTH_BITS(SMOOTH_BITS),
        .BRIEF_PATTERN(BRIEF_PATTERN)
    ) u_brief (
        .clock(clock),
        .beat(beat[7]),
        .address(beat_x[7]),
        .next_address(next_column(beat_x[7])),
        .smoothed(smoothed_delayed[7]),
        .descriptor(descriptor)
    );

    // c9: the record.
    logic record_valid_9, last_pixel_9, last_pixel;
    logic [RECORD_BITS-1:0] record_9;
    logic [2:0] scale_9;
    logic signed [63:0] response_9;
    always_ff @(posedge clock) begin
        // A flag the FIFO still held from an image cut short (a reset, an early s_tuser) names a
        // pixel outside this image's border: it is not emitted.
        record_valid_9 <= beat[8] && key_point && beat_x[8] >= COLUMN_BITS'(2 * REACH)
                       && beat_y[8] >= ROW_BITS'(2 * REACH);
        record_9 <= {descriptor, 10'(beat_x[8]) - 10'(REACH), 10'(beat_y[8]) - 10'(REACH)};
        scale_9 <= observed_scale;
        response_9 <= observed_response;
        last_pixel_9 <= beat[8] && beat_x[8] == COLUMN_BITS'(WIDTH - 1)
                     && beat_y[8] == ROW_BITS'(HEIGHT - 1);
        if (reset) begin
            record_valid_9 <= 1'b0;
            last_pixel_9 <= 1'b0;
        end
    end
`ifdef BINOFEAT_INJECT_EXTRA_STAGE
    // The unit test's injected fault: one more register before the output (never synthesized).
    always_ff @(posedge clock) begin
        record_valid <= record_valid_9 && !reset;
        record <= record_9;
        record_scale <= scale_9;
        record_response <= response_9;
        last_pixel <= last_pixel_9 && !reset;
    end
`else
    assign record_valid = record_valid_9;
    assign record = record_9;
    assign record_scale = scale_9;
    assign record_response = response_9;
    assign last_pixel = last_pixel_9;
`endif
    always_ff @(posedge clock) image_done <= last_pixel && !reset;
endmodule
