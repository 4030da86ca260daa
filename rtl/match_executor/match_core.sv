// One match core (the paper's Figure 7). The query descriptor A is its group's register; the
// candidates B arrive one per cycle from the block RAM's output register. The core XORs them
// with A and counts the ones (a tree of adders over groups of three XORed bit pairs: one LUT6_2
// per group), delays the distance through DISTANCE_STAGES registers (0 or more: the pipeline the
// executor's CORE_LATENCY names) and compares it with the Hamming distance register: only a
// strictly smaller distance replaces it, so among equal distances the earliest candidate wins.
// With RATIO_TEST a second register keeps the second-smallest distance.
//
// The candidate's valid bit, index and point travel in the executor's shared pipeline and reach
// this core's comparator together with the delayed distance (compare_*). `clear` resets the
// registers (CLEAR, and the load of a new query).
module match_core #(
    parameter int DESCRIPTOR_BITS = 128,
    parameter int COORDINATE_BITS = 10,
    parameter int INDEX_BITS = 10,
    parameter int DISTANCE_STAGES = 1,
    parameter bit RATIO_TEST = 1'b1,
    localparam int DISTANCE_BITS = $clog2(DESCRIPTOR_BITS + 1)
) (
    input logic clock,
    input logic clear,
    input logic [DESCRIPTOR_BITS-1:0] query_descriptor,
    input logic [DESCRIPTOR_BITS-1:0] candidate_descriptor,  // the RAM's output register
    input logic compare_valid,
    input logic [INDEX_BITS-1:0] compare_index,
    input logic [COORDINATE_BITS-1:0] compare_x,
    input logic [COORDINATE_BITS-1:0] compare_y,
    output logic best_valid,
    output logic [DISTANCE_BITS-1:0] best_distance,
    output logic [INDEX_BITS-1:0] best_index,
    output logic [COORDINATE_BITS-1:0] best_x,
    output logic [COORDINATE_BITS-1:0] best_y,
    output logic second_valid,
    output logic [DISTANCE_BITS-1:0] second_distance
);
    localparam int GROUPS = (DESCRIPTOR_BITS + 2) / 3;

    // Level 0: the ones among three XORed bit pairs (one LUT6_2 each); then each level adds
    // pairs of the one below (a node without a partner is passed on) until one sum is left.
    localparam int LEVELS = $clog2(GROUPS);
    logic [3*GROUPS-1:0] difference;
    // Node g of level l at [(l * GROUPS + g) * DISTANCE_BITS +: DISTANCE_BITS]; the slots past a
    // level's last node are unused.
    /* verilator lint_off UNUSEDSIGNAL */
    wire [DISTANCE_BITS*GROUPS*(LEVELS+1)-1:0] tree  /*verilator split_var*/;
    /* verilator lint_on UNUSEDSIGNAL */
    assign difference = (3 * GROUPS)'({query_descriptor ^ candidate_descriptor});
    for (genvar l = 0; l <= LEVELS; l++) begin : g_level
        localparam int NODES = (GROUPS + (1 << l) - 1) >> l;
        for (genvar g = 0; g < NODES; g++) begin : g_node
            localparam int AT = (l * GROUPS + g) * DISTANCE_BITS;
            localparam int BELOW = ((l - 1) * GROUPS + 2 * g) * DISTANCE_BITS;
            if (l == 0) begin : g_leaf
                assign tree[AT+:DISTANCE_BITS] = DISTANCE_BITS'(difference[3*g]) +
                    DISTANCE_BITS'(difference[3*g+1]) + DISTANCE_BITS'(difference[3*g+2]);
            end else if (2 * g + 1 < ((GROUPS + (1 << (l - 1)) - 1) >> (l - 1))) begin : g_sum
                assign tree[AT+:DISTANCE_BITS] =
                    tree[BELOW+:DISTANCE_BITS] + tree[BELOW+DISTANCE_BITS+:DISTANCE_BITS];
            end else begin : g_pass
                assign tree[AT+:DISTANCE_BITS] = tree[BELOW+:DISTANCE_BITS];
            end
        end
    end

    logic [DISTANCE_BITS-1:0] sum, compare_distance;
    assign sum = tree[LEVELS*GROUPS*DISTANCE_BITS+:DISTANCE_BITS];
    if (DISTANCE_STAGES == 0) begin : g_no_stage
        assign compare_distance = sum;
    end else begin : g_stages
        logic [DISTANCE_BITS-1:0] delayed[DISTANCE_STAGES];
        always_ff @(posedge clock) begin
            delayed[0] <= sum;
            for (int k = 1; k < DISTANCE_STAGES; k++) delayed[k] <= delayed[k-1];
        end
        assign compare_distance = delayed[DISTANCE_STAGES-1];
    end

    logic replaces_best;
    assign replaces_best = compare_valid && (!best_valid || compare_distance < best_distance);

    always_ff @(posedge clock) begin
        if (clear) begin
            best_valid <= 1'b0;
        end else if (replaces_best) begin
            best_valid <= 1'b1;
            best_distance <= compare_distance;
            best_index <= compare_index;
            best_x <= compare_x;
            best_y <= compare_y;
        end
    end

    if (RATIO_TEST) begin : g_second
        logic replaces_second;
        assign replaces_second = compare_valid && !replaces_best &&
            (!second_valid || compare_distance < second_distance);
        always_ff @(posedge clock) begin
            if (clear) begin
                second_valid <= 1'b0;
            end else if (replaces_best) begin
                second_valid <= best_valid;
                second_distance <= best_distance;
            end else if (replaces_second) begin
                second_valid <= 1'b1;
                second_distance <= compare_distance;
            end
        end
    end else begin : g_no_second
        assign second_valid = 1'b0;
        assign second_distance = '0;
    end
endmodule
