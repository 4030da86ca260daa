// The checks of a finished core (core_result of src/algorithm/match.hpp), one result per cycle:
// TRANSPORT sends the cores' results through one checker, slot by slot. A result passes when
// the core has a best candidate and
//   its distance <= hamming_threshold (threshold check);
//   stereo, with the left-right check on: the reverse pass named this query for its best point;
//   with the ratio test on (ratio_percent > 0) and a second-best distance:
//     distance x 100 < ratio_percent x second (as shift-adds, no DSP);
//   stereo: |yL - yR| <= parallel_tolerance and 0 <= xL - xR <= max_disparity (parallel check).
// The thresholds are the registers as the executor sampled them at the frame's start, saturated
// to the widths where they still mean the same (match_executor.sv, saturate_*).
module match_result_check #(
    parameter int COORDINATE_BITS = 10,
    parameter int INDEX_BITS = 10,
    parameter int DISTANCE_BITS = 8,
    parameter int RATIO_BITS = 7
) (
    input logic stereo,
    input logic signed [DISTANCE_BITS:0] hamming_threshold,  // -1: nothing passes
    input logic signed [COORDINATE_BITS+1:0] parallel_tolerance,
    input logic signed [COORDINATE_BITS+1:0] max_disparity,
    input logic [RATIO_BITS-1:0] ratio_percent,  // 0: off
    input logic left_right,
    input logic best_valid,
    input logic [DISTANCE_BITS-1:0] best_distance,
    input logic second_valid,
    input logic [DISTANCE_BITS-1:0] second_distance,
    input logic [COORDINATE_BITS-1:0] query_x,
    input logic [COORDINATE_BITS-1:0] query_y,
    input logic [COORDINATE_BITS-1:0] best_x,
    input logic [COORDINATE_BITS-1:0] best_y,
    input logic [INDEX_BITS-1:0] query_index,
    input logic [INDEX_BITS-1:0] reverse_best,  // the reverse pass's table at the best index
    output logic pass
);
    localparam int PRODUCT_BITS = DISTANCE_BITS + RATIO_BITS;

    logic threshold_ok, left_right_ok, ratio_ok, parallel_ok;
    logic signed [COORDINATE_BITS:0] disparity, vertical;
    logic [COORDINATE_BITS:0] vertical_magnitude;
    logic [PRODUCT_BITS-1:0] best_times_100, ratio_times_second;

    always_comb begin
        threshold_ok = $signed({1'b0, best_distance}) <= hamming_threshold;
        left_right_ok = !(stereo && left_right) || reverse_best == query_index;

        best_times_100 = (PRODUCT_BITS'(best_distance) << 6) +
            (PRODUCT_BITS'(best_distance) << 5) + (PRODUCT_BITS'(best_distance) << 2);
        ratio_times_second = '0;
        for (int i = 0; i < RATIO_BITS; i++)
            if (ratio_percent[i]) ratio_times_second = ratio_times_second +
                (PRODUCT_BITS'(second_distance) << i);
        ratio_ok = ratio_percent == '0 || !second_valid || best_times_100 < ratio_times_second;

        disparity = $signed({1'b0, query_x}) - $signed({1'b0, best_x});
        vertical = $signed({1'b0, query_y}) - $signed({1'b0, best_y});
        vertical_magnitude = vertical < 0 ? $unsigned(-vertical) : $unsigned(vertical);
        parallel_ok = !stereo || ($signed({1'b0, vertical_magnitude}) <= parallel_tolerance &&
                                  disparity >= 0 && $signed({disparity[COORDINATE_BITS], disparity})
                                  <= max_disparity);

        pass = best_valid && threshold_ok && left_right_ok && ratio_ok && parallel_ok;
    end
endmodule
