// The averaging filter (the paper's Section 3: the 9x9 box sum from the integral window, no
// division: both sides of a BRIEF compare carry 81). At a beat (c0) the integral words of rows
// Y + 1 and Y - 8 of column X + 1 give a strip of the column; a shift register of ten strips
// gives, in c1, the box sum centred on pixel (X - 4, Y - 4) as the difference of its strips at
// columns X + 1 and X - 8 (one adder and two subtractors in all). Integral row 0 and column 0
// are zero and not stored (the line buffer holds rows of this image only from row 1): the top
// word is taken as 0 on rows Y < 9, the left strip as 0 at X = 8. The sum is registered:
// valid in c2, SMOOTH_BITS wide (81 x 255 < 2^15; narrower only with an integral word narrower
// than that, where it wraps as kernels.hpp's does).
module feature_extractor_averaging_filter #(
    parameter int INTEGRAL_BITS = 28,
    parameter int COLUMN_BITS = 10,
    parameter int ROW_BITS = 9,
    localparam int SMOOTH_BITS = INTEGRAL_BITS < 15 ? INTEGRAL_BITS : 15
) (
    input logic clock,
    input logic beat,  // c0
    input logic [ROW_BITS-1:0] row,  // c0: the beat's Y
    input logic [SMOOTH_BITS-1:0] bottom,  // c0: integral row Y + 1, column X + 1 (low bits)
    input logic [SMOOTH_BITS-1:0] top,  // c0: integral row Y - 8, column X + 1 (low bits)
    input logic [COLUMN_BITS-1:0] column,  // c1: the beat's X
    output logic [SMOOTH_BITS-1:0] smoothed  // c2: the 9x9 sum centred on (X - 4, Y - 4)
);
    localparam int SIDE = 9;

    logic [SMOOTH_BITS-1:0] strip;
    assign strip = bottom - (row < ROW_BITS'(SIDE) ? '0 : top);

    logic [SMOOTH_BITS-1:0] strips[SIDE+1];  // column X + 1 - d
    always_ff @(posedge clock) begin
        if (beat) begin
            strips[0] <= strip;
            for (int d = 1; d <= SIDE; d++) strips[d] <= strips[d-1];
        end
    end

    always_ff @(posedge clock) begin
        smoothed <= strips[0] - (column == COLUMN_BITS'(SIDE - 1) ? '0 : strips[SIDE]);
    end
endmodule
