// The match executor (the paper's Figures 6-8): CORES match-core groups, each a trace core
// (current left against previous left) and a stereo core (current left against current right)
// sharing the group's query register A, driven by the FSM LOAD -> RUNNING -> TRANSPORT -> CLEAR.
// Per iteration of g = min(CORES, remaining) queries:
//   LOAD      g cycles: cycle i reads query q0 + i; it enters group i's A a cycle later.
//   RUNNING   candidate j is read in cycle j, to every core at once (RP to the trace cores, RR
//             to the stereo cores; a kind that is off reads nothing); after the last one an end
//             marker follows the candidates down the pipeline (the block RAM's output register,
//             CORE_LATENCY - 1 distance registers) and RUNNING DONE is the marker reaching the
//             register before the comparators: max(|RR|, |RP|) + CORE_LATENCY cycles.
//   TRANSPORT one cycle per enabled core (trace then stereo, group by group), each through the
//             one result checker; a passing result is offered to the Tx FIFO (tx_valid) and its
//             slot lasts until tx_ready.
//   CLEAR     CLEAR_CYCLES cycles; the cores are reset.
// Trace cores are off when there is no previous frame, stereo cores when not binocular. With the
// left-right check (register LEFT_RIGHT) a reverse pass comes first: RR points are the queries
// (on the stereo cores) and RL the candidates, and TRANSPORT writes each core's best left index
// into a table that the forward stereo results must then name their query in.
// The end-of-frame word (tx_end_of_frame, data 0) follows the last iteration; a frame whose
// sections are ready starts in the cycle the executor is idle and its previous end-of-frame word
// leaves: that cycle is its first LOAD cycle.
//
// The registers of docs/registers.md are inputs sampled at every frame's start. The sizes are
// parameters; CORE_LATENCY and CLEAR_CYCLES size the pipeline and the CLEAR counter.
module match_executor #(
    parameter int CORES = 8,
    parameter int SECTION_RECORDS = 1024,
    parameter int CORE_LATENCY = 2,  // >= 1: the block RAM's output register + distance stages
    parameter int CLEAR_CYCLES = 1,
    parameter int COORDINATE_BITS = 10,
    parameter int DESCRIPTOR_BITS = 128,
    parameter bit RATIO_TEST = 1'b1,  // the second-best registers (register RATIO_PERCENT)
    parameter bit LEFT_RIGHT_CHECK = 1'b1,  // the reverse pass and its table (LEFT_RIGHT)
    localparam int RECORD_BITS = DESCRIPTOR_BITS + 2 * COORDINATE_BITS,
    localparam int SECTION_BITS = 3,
    localparam int INDEX_BITS = $clog2(SECTION_RECORDS),
    localparam int COUNT_BITS = $clog2(SECTION_RECORDS + 1)
) (
    input logic clock,
    input logic reset,
    input logic binocular,

    input logic [31:0] hamming_threshold,
    input logic [31:0] parallel_tolerance,
    input logic [31:0] max_disparity,
    input logic [31:0] ratio_percent,
    /* verilator lint_off UNUSEDSIGNAL */
    input logic [31:0] left_right,  // bit 0
    /* verilator lint_on UNUSEDSIGNAL */

    input  logic                    frame_valid,
    input  logic [SECTION_BITS-1:0] frame_left_section,
    input  logic [SECTION_BITS-1:0] frame_right_section,
    input  logic [SECTION_BITS-1:0] frame_previous_section,
    input  logic                    frame_has_previous,
    input  logic [  COUNT_BITS-1:0] frame_left_count,
    input  logic [  COUNT_BITS-1:0] frame_right_count,
    input  logic [  COUNT_BITS-1:0] frame_previous_count,
    output logic                    frame_take,
    output logic                    release_previous,
    output logic [SECTION_BITS-1:0] release_previous_section,
    output logic                    release_right,
    output logic [SECTION_BITS-1:0] release_right_section,

    output logic                    rl_read_enable,
    output logic [SECTION_BITS-1:0] rl_read_section,
    output logic [  INDEX_BITS-1:0] rl_read_index,
    input  logic [ RECORD_BITS-1:0] rl_read_record,
    output logic                    rr_read_enable,
    output logic [SECTION_BITS-1:0] rr_read_section,
    output logic [  INDEX_BITS-1:0] rr_read_index,
    input  logic [ RECORD_BITS-1:0] rr_read_record,
    output logic                    rp_read_enable,
    output logic [SECTION_BITS-1:0] rp_read_section,
    output logic [  INDEX_BITS-1:0] rp_read_index,
    input  logic [ RECORD_BITS-1:0] rp_read_record,

    output logic        tx_valid,
    input  logic        tx_ready,
    output logic [63:0] tx_data,
    output logic        tx_end_of_frame,

    output logic [2:0] fsm_state,  // this cycle's state: IDLE 0, LOAD 1, RUNNING 2, TRANSPORT 3, CLEAR 4
    output logic [COUNT_BITS-1:0] iteration_query  // q0: the iteration's first query
);
    localparam int DISTANCE_BITS = $clog2(DESCRIPTOR_BITS + 1);
    localparam int RATIO_BITS = 7;  // ratio_percent saturates at 127 (>= 101 all mean the same)
`ifdef BINOFEAT_INJECT_EXTRA_STAGE
    localparam int DISTANCE_STAGES = CORE_LATENCY;  // a fault for the unit test to catch
`else
    localparam int DISTANCE_STAGES = CORE_LATENCY - 1;
`endif
    localparam int CORE_BITS = CORES > 1 ? $clog2(CORES) : 1;
    localparam int GROUP_BITS = $clog2(CORES + 1);
    localparam int COUNTER_BITS = $clog2(SECTION_RECORDS + 2 * CORES + CLEAR_CYCLES + 2);
    localparam logic [2:0] IDLE = 3'd0, LOAD = 3'd1, RUNNING = 3'd2, TRANSPORT = 3'd3,
        CLEAR = 3'd4;

    // (Functions assign their name: Yosys 0.23 has no `return`.)
    function automatic logic [GROUP_BITS-1:0] group_of(input logic [COUNT_BITS-1:0] remaining);
        group_of = remaining < COUNT_BITS'(CORES) ? GROUP_BITS'(remaining) : GROUP_BITS'(CORES);
    endfunction
    function automatic logic signed [DISTANCE_BITS:0] saturate_threshold(input logic [31:0] v);
        if (v[31]) saturate_threshold = '1;
        else if (v > 32'((1 << DISTANCE_BITS) - 1))
            saturate_threshold = (DISTANCE_BITS + 1)'((1 << DISTANCE_BITS) - 1);
        else saturate_threshold = (DISTANCE_BITS + 1)'(v);
    endfunction
    function automatic logic signed [COORDINATE_BITS+1:0] saturate_coordinate(input logic [31:0] v);
        if (v[31]) saturate_coordinate = '1;
        else if (v > 32'((1 << (COORDINATE_BITS + 1)) - 1))
            saturate_coordinate = (COORDINATE_BITS + 2)'((1 << (COORDINATE_BITS + 1)) - 1);
        else saturate_coordinate = (COORDINATE_BITS + 2)'(v);
    endfunction
    function automatic logic [RATIO_BITS-1:0] saturate_ratio(input logic [31:0] v);
        if (v[31]) saturate_ratio = '0;
        else if (v > 32'((1 << RATIO_BITS) - 1)) saturate_ratio = '1;
        else saturate_ratio = RATIO_BITS'(v);
    endfunction

    // The frame's context, taken at its start.
    logic [2:0] state;
    logic [COUNTER_BITS-1:0] counter;
    logic [COUNT_BITS-1:0] query_base, queries, candidates, forward_queries, forward_candidates;
    logic [GROUP_BITS-1:0] group_count;
    logic reverse_pass, trace_enabled, stereo_enabled, left_right_on, end_of_frame_pending;
    logic [SECTION_BITS-1:0] rl_section, rr_section, rp_section;
    logic [COUNT_BITS-1:0] rr_count, rp_count;
    logic signed [DISTANCE_BITS:0] threshold_register;
    logic signed [COORDINATE_BITS+1:0] tolerance_register, disparity_register;
    logic [RATIO_BITS-1:0] ratio_register;

    // A frame's plan, from the multi buffer's frame port.
    logic start, start_work, start_reverse, start_trace, start_stereo;
    logic [COUNT_BITS-1:0] start_queries, start_forward_queries, start_forward_candidates;
    always_comb begin
        start_trace = frame_has_previous;
        start_stereo = binocular;
        start_reverse = LEFT_RIGHT_CHECK && binocular && left_right[0] && frame_right_count != 0;
        start_forward_queries = start_trace || start_stereo ? frame_left_count : '0;
        start_forward_candidates = '0;
        if (start_stereo) start_forward_candidates = frame_right_count;
        if (start_trace && frame_previous_count > start_forward_candidates)
            start_forward_candidates = frame_previous_count;
        start_queries = start_reverse ? frame_right_count : start_forward_queries;
        start_work = start_queries != '0;
        start = state == IDLE && frame_valid && (!end_of_frame_pending || tx_ready);
    end

    // This cycle's state: the registered one, or a frame's first at its start.
    logic [2:0] active_state;
    logic [COUNTER_BITS-1:0] active_counter;
    logic [COUNT_BITS-1:0] active_base;
    logic [GROUP_BITS-1:0] active_group;
    logic active_reverse;
    logic [SECTION_BITS-1:0] active_rl_section, active_rr_section;
    always_comb begin
        active_state = state;
        active_counter = counter;
        active_base = query_base;
        active_group = group_count;
        active_reverse = reverse_pass;
        active_rl_section = rl_section;
        active_rr_section = rr_section;
        if (start) begin
            active_state = start_work ? LOAD : IDLE;
            active_counter = '0;
            active_base = '0;
            active_group = group_of(start_queries);
            active_reverse = start_reverse;
            active_rl_section = frame_left_section;
            active_rr_section = frame_right_section;
        end
    end
    assign fsm_state = active_state;
    assign iteration_query = active_base;
    assign frame_take = start;

    // Reads: LOAD takes queries (RL, or RR in the reverse pass), RUNNING the candidates.
    logic loading, issuing, issue_trace, issue_stereo;
    logic [INDEX_BITS-1:0] load_index, candidate_index;
    always_comb begin
        loading = active_state == LOAD;
        issuing = state == RUNNING;
        load_index = INDEX_BITS'(active_base + COUNT_BITS'(active_counter));
        candidate_index = INDEX_BITS'(counter);
        issue_trace = issuing && !reverse_pass && trace_enabled &&
            counter < COUNTER_BITS'(rp_count);
        issue_stereo = issuing && (reverse_pass ? counter < COUNTER_BITS'(candidates) :
                                   stereo_enabled && counter < COUNTER_BITS'(rr_count));
        rl_read_enable = (loading && !active_reverse) || (issue_stereo && reverse_pass);
        rl_read_section = active_rl_section;
        rl_read_index = loading ? load_index : candidate_index;
        rr_read_enable = (loading && active_reverse) || (issue_stereo && !reverse_pass);
        rr_read_section = active_rr_section;
        rr_read_index = loading ? load_index : candidate_index;
        rp_read_enable = issue_trace;
        rp_read_section = rp_section;
        rp_read_index = candidate_index;
    end

    // The candidate pipeline: stage 1 is the block RAM's output register; the bundle (valid
    // bits, the end marker, index and points) is delayed as the cores delay their distances.
    localparam int BUNDLE_BITS = 3 + INDEX_BITS + 4 * COORDINATE_BITS;
    logic load_valid_1, load_from_right_1;
    logic [CORE_BITS-1:0] load_core_1;
    logic trace_valid_1, stereo_valid_1, marker_1, stereo_from_left_1;
    logic [INDEX_BITS-1:0] index_1;
    logic marker_0;
    assign marker_0 = issuing && counter == COUNTER_BITS'(candidates);
    always_ff @(posedge clock) begin
        load_valid_1 <= !reset && loading;
        load_core_1 <= CORE_BITS'(active_counter);
        load_from_right_1 <= active_reverse;
        trace_valid_1 <= !reset && issue_trace;
        stereo_valid_1 <= !reset && issue_stereo;
        marker_1 <= !reset && marker_0;
        stereo_from_left_1 <= reverse_pass;
        index_1 <= candidate_index;
    end
    logic [RECORD_BITS-1:0] query_record, trace_candidate, stereo_candidate;
    assign query_record = load_from_right_1 ? rr_read_record : rl_read_record;
    assign trace_candidate = rp_read_record;
    assign stereo_candidate = stereo_from_left_1 ? rl_read_record : rr_read_record;

    logic [BUNDLE_BITS-1:0] bundle_1, bundle_compare;
    logic marker_before_compare;
    assign bundle_1 = {trace_valid_1, stereo_valid_1, marker_1, index_1,
                       trace_candidate[2*COORDINATE_BITS-1:0],
                       stereo_candidate[2*COORDINATE_BITS-1:0]};
    if (DISTANCE_STAGES == 0) begin : g_no_delay
        assign bundle_compare = bundle_1;
        assign marker_before_compare = marker_0;
    end else begin : g_delay
        logic [BUNDLE_BITS-1:0] delayed[DISTANCE_STAGES];
        always_ff @(posedge clock) begin
            delayed[0] <= bundle_1;
            for (int k = 1; k < DISTANCE_STAGES; k++) delayed[k] <= delayed[k-1];
            if (reset) for (int k = 0; k < DISTANCE_STAGES; k++) delayed[k][BUNDLE_BITS-1-:3] <= '0;
        end
        assign bundle_compare = delayed[DISTANCE_STAGES-1];
        if (DISTANCE_STAGES == 1) begin : g_one
            assign marker_before_compare = marker_1;
        end else begin : g_more
            assign marker_before_compare = delayed[DISTANCE_STAGES-2][BUNDLE_BITS-3];
        end
    end
    logic compare_trace_valid, compare_stereo_valid;
    logic [INDEX_BITS-1:0] compare_index;
    logic [COORDINATE_BITS-1:0] compare_trace_x, compare_trace_y, compare_stereo_x, compare_stereo_y;
    /* verilator lint_off UNUSEDSIGNAL */
    logic compare_marker;
    /* verilator lint_on UNUSEDSIGNAL */
    assign {compare_trace_valid, compare_stereo_valid, compare_marker, compare_index, compare_trace_x,
            compare_trace_y, compare_stereo_x, compare_stereo_y} = bundle_compare;
    logic running_done;
    assign running_done = issuing && marker_before_compare;

    // The core groups.
    logic [COORDINATE_BITS-1:0] query_x[CORES], query_y[CORES];
    logic trace_best_valid[CORES], stereo_best_valid[CORES];
    logic [DISTANCE_BITS-1:0] trace_best_distance[CORES], stereo_best_distance[CORES];
    /* verilator lint_off UNUSEDSIGNAL */  // read only by the left-right table
    logic [INDEX_BITS-1:0] stereo_best_index[CORES];
    /* verilator lint_on UNUSEDSIGNAL */
    logic [COORDINATE_BITS-1:0] trace_best_x[CORES], trace_best_y[CORES];
    logic [COORDINATE_BITS-1:0] stereo_best_x[CORES], stereo_best_y[CORES];
    logic trace_second_valid[CORES], stereo_second_valid[CORES];
    logic [DISTANCE_BITS-1:0] trace_second_distance[CORES], stereo_second_distance[CORES];
    for (genvar j = 0; j < CORES; j++) begin : g_group
        logic [RECORD_BITS-1:0] query;  // A
        logic loaded, clear, enabled;
        assign loaded = load_valid_1 && load_core_1 == CORE_BITS'(j);
        assign clear = reset || state == CLEAR || loaded;
        assign enabled = GROUP_BITS'(j) < group_count;
        always_ff @(posedge clock) if (loaded) query <= query_record;
        assign query_x[j] = query[2*COORDINATE_BITS-1:COORDINATE_BITS];
        assign query_y[j] = query[COORDINATE_BITS-1:0];
        /* verilator lint_off UNUSEDSIGNAL */
        logic [INDEX_BITS-1:0] trace_best_index;
        /* verilator lint_on UNUSEDSIGNAL */
        match_core #(
            .DESCRIPTOR_BITS(DESCRIPTOR_BITS),
            .COORDINATE_BITS(COORDINATE_BITS),
            .INDEX_BITS(INDEX_BITS),
            .DISTANCE_STAGES(DISTANCE_STAGES),
            .RATIO_TEST(RATIO_TEST)
        ) trace_core (
            .clock(clock),
            .clear(clear),
            .query_descriptor(query[RECORD_BITS-1:2*COORDINATE_BITS]),
            .candidate_descriptor(trace_candidate[RECORD_BITS-1:2*COORDINATE_BITS]),
            .compare_valid(compare_trace_valid && enabled),
            .compare_index(compare_index),
            .compare_x(compare_trace_x),
            .compare_y(compare_trace_y),
            .best_valid(trace_best_valid[j]),
            .best_distance(trace_best_distance[j]),
            .best_index(trace_best_index),
            .best_x(trace_best_x[j]),
            .best_y(trace_best_y[j]),
            .second_valid(trace_second_valid[j]),
            .second_distance(trace_second_distance[j])
        );
        match_core #(
            .DESCRIPTOR_BITS(DESCRIPTOR_BITS),
            .COORDINATE_BITS(COORDINATE_BITS),
            .INDEX_BITS(INDEX_BITS),
            .DISTANCE_STAGES(DISTANCE_STAGES),
            .RATIO_TEST(RATIO_TEST)
        ) stereo_core (
            .clock(clock),
            .clear(clear),
            .query_descriptor(query[RECORD_BITS-1:2*COORDINATE_BITS]),
            .candidate_descriptor(stereo_candidate[RECORD_BITS-1:2*COORDINATE_BITS]),
            .compare_valid(compare_stereo_valid && enabled),
            .compare_index(compare_index),
            .compare_x(compare_stereo_x),
            .compare_y(compare_stereo_y),
            .best_valid(stereo_best_valid[j]),
            .best_distance(stereo_best_distance[j]),
            .best_index(stereo_best_index[j]),
            .best_x(stereo_best_x[j]),
            .best_y(stereo_best_y[j]),
            .second_valid(stereo_second_valid[j]),
            .second_distance(stereo_second_distance[j])
        );
    end

    // TRANSPORT: slot `counter` names a core and a kind; its result goes through the checker.
    logic both_kinds, slot_stereo, slot_last, pass, advance;
    logic [CORE_BITS-1:0] slot_core;
    logic [COUNTER_BITS-1:0] slots;
    logic slot_best_valid, slot_second_valid;
    logic [DISTANCE_BITS-1:0] slot_best_distance, slot_second_distance;
    logic [COORDINATE_BITS-1:0] slot_best_x, slot_best_y;
    logic [INDEX_BITS-1:0] slot_query_index, slot_reverse_best;
    always_comb begin
        both_kinds = !reverse_pass && trace_enabled && stereo_enabled;
        slots = both_kinds ? COUNTER_BITS'(2 * group_count) : COUNTER_BITS'(group_count);
        slot_core = both_kinds ? CORE_BITS'(counter >> 1) : CORE_BITS'(counter);
        slot_stereo = reverse_pass || (both_kinds ? counter[0] : stereo_enabled);
        slot_last = counter == slots - 1'b1;
        slot_best_valid = slot_stereo ? stereo_best_valid[slot_core] : trace_best_valid[slot_core];
        slot_best_distance = slot_stereo ? stereo_best_distance[slot_core] :
            trace_best_distance[slot_core];
        slot_best_x = slot_stereo ? stereo_best_x[slot_core] : trace_best_x[slot_core];
        slot_best_y = slot_stereo ? stereo_best_y[slot_core] : trace_best_y[slot_core];
        slot_second_valid = slot_stereo ? stereo_second_valid[slot_core] :
            trace_second_valid[slot_core];
        slot_second_distance = slot_stereo ? stereo_second_distance[slot_core] :
            trace_second_distance[slot_core];
        slot_query_index = INDEX_BITS'(query_base + COUNT_BITS'(slot_core));
    end

    if (LEFT_RIGHT_CHECK) begin : g_reverse_table
        // The reverse pass's best left index of every right point (distributed RAM: read in the
        // TRANSPORT slot that needs it).
        logic [INDEX_BITS-1:0] reverse_table[SECTION_RECORDS];
        always_ff @(posedge clock)
            if (state == TRANSPORT && reverse_pass)
                reverse_table[INDEX_BITS'(query_base + COUNT_BITS'(counter))] <=
                    stereo_best_index[CORE_BITS'(counter)];
        assign slot_reverse_best = reverse_table[stereo_best_index[slot_core]];
    end else begin : g_no_reverse_table
        assign slot_reverse_best = '0;
    end

    match_result_check #(
        .COORDINATE_BITS(COORDINATE_BITS),
        .INDEX_BITS(INDEX_BITS),
        .DISTANCE_BITS(DISTANCE_BITS),
        .RATIO_BITS(RATIO_BITS)
    ) check (
        .stereo(slot_stereo),
        .hamming_threshold(threshold_register),
        .parallel_tolerance(tolerance_register),
        .max_disparity(disparity_register),
        .ratio_percent(RATIO_TEST ? ratio_register : '0),
        .left_right(left_right_on),
        .best_valid(slot_best_valid),
        .best_distance(slot_best_distance),
        .second_valid(slot_second_valid),
        .second_distance(slot_second_distance),
        .query_x(query_x[slot_core]),
        .query_y(query_y[slot_core]),
        .best_x(slot_best_x),
        .best_y(slot_best_y),
        .query_index(slot_query_index),
        .reverse_best(slot_reverse_best),
        .pass(pass)
    );

    // The Tx FIFO port: results in TRANSPORT, the end-of-frame word when idle.
    logic result_valid, end_of_frame_valid, end_of_frame_sent, end_of_taken_frame;
    always_comb begin
        result_valid = state == TRANSPORT && !reverse_pass && pass;
        end_of_frame_valid = state == IDLE && (end_of_frame_pending || (frame_valid && !start_work));
        tx_valid = result_valid || end_of_frame_valid;
        tx_end_of_frame = end_of_frame_valid;
        tx_data = end_of_frame_valid ? 64'd0 :
            {!slot_stereo, query_x[slot_core], query_y[slot_core], slot_best_x, slot_best_y,
             slot_best_distance, (64 - 1 - 4 * COORDINATE_BITS - DISTANCE_BITS)'(0)};
        advance = reverse_pass || !pass || tx_ready;
        end_of_frame_sent = end_of_frame_valid && tx_ready;
        end_of_taken_frame = end_of_frame_sent && !end_of_frame_pending;  // a frame without work
        release_previous = end_of_frame_sent && (end_of_taken_frame ? start_trace : trace_enabled);
        release_previous_section = end_of_taken_frame ? frame_previous_section : rp_section;
        release_right = end_of_frame_sent && (end_of_taken_frame ? start_stereo : stereo_enabled);
        release_right_section = end_of_taken_frame ? frame_right_section : rr_section;
    end

    // After an iteration's CLEAR: the next iteration, the forward pass, or the frame's end.
    logic [2:0] after_state;
    logic [COUNT_BITS-1:0] next_base;
    always_comb begin
        next_base = query_base + COUNT_BITS'(group_count);
        if (next_base < queries || (reverse_pass && forward_queries != '0)) after_state = LOAD;
        else after_state = IDLE;
    end

    always_ff @(posedge clock) begin
        if (reset) begin
            state <= IDLE;
            counter <= '0;
            end_of_frame_pending <= 1'b0;
            reverse_pass <= 1'b0;
            trace_enabled <= 1'b0;
            stereo_enabled <= 1'b0;
            group_count <= '0;
        end else begin
            if (start) begin
                rl_section <= frame_left_section;
                rr_section <= frame_right_section;
                rp_section <= frame_previous_section;
                rr_count <= frame_right_count;
                rp_count <= frame_previous_count;
                trace_enabled <= start_trace;
                stereo_enabled <= start_stereo;
                left_right_on <= LEFT_RIGHT_CHECK && left_right[0];
                threshold_register <= saturate_threshold(hamming_threshold);
                tolerance_register <= saturate_coordinate(parallel_tolerance);
                disparity_register <= saturate_coordinate(max_disparity);
                ratio_register <= saturate_ratio(ratio_percent);
                reverse_pass <= start_reverse;
                queries <= start_queries;
                candidates <= start_reverse ? frame_left_count : start_forward_candidates;
                forward_queries <= start_forward_queries;
                forward_candidates <= start_forward_candidates;
                query_base <= '0;
                group_count <= active_group;
                end_of_frame_pending <= !start_work && !(end_of_taken_frame);
            end else if (end_of_frame_sent) begin
                end_of_frame_pending <= 1'b0;
            end
            case (active_state)
                LOAD: begin
                    state <= LOAD;
                    counter <= active_counter + 1'b1;
                    if (active_counter == COUNTER_BITS'(active_group) - 1'b1) begin
                        state <= RUNNING;
                        counter <= '0;
                    end
                end
                RUNNING: begin
                    if (running_done) begin
                        state <= TRANSPORT;
                        counter <= '0;
                    end else if (counter <= COUNTER_BITS'(candidates)) begin
                        counter <= counter + 1'b1;
                    end
                end
                TRANSPORT, CLEAR: begin
                    if (active_state == TRANSPORT && advance) counter <= counter + 1'b1;
                    if (active_state == CLEAR) counter <= counter + 1'b1;
                    if ((active_state == TRANSPORT && advance && slot_last && CLEAR_CYCLES > 0)) begin
                        state <= CLEAR;
                        counter <= '0;
                    end else if ((active_state == TRANSPORT && advance && slot_last) ||
                                 (active_state == CLEAR &&
                                  counter == COUNTER_BITS'(CLEAR_CYCLES - 1))) begin
                        state <= after_state;
                        counter <= '0;
                        if (next_base < queries) begin
                            query_base <= next_base;
                            group_count <= group_of(queries - next_base);
                        end else if (reverse_pass) begin
                            reverse_pass <= 1'b0;
                            queries <= forward_queries;
                            candidates <= forward_candidates;
                            query_base <= '0;
                            group_count <= group_of(forward_queries);
                        end
                        if (after_state == IDLE) end_of_frame_pending <= 1'b1;
                    end
                end
                default: ;
            endcase
        end
    end
endmodule
