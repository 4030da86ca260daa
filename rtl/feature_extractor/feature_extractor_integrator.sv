// The integrator (the paper's Figure 3): integral word I(X + 1, Y + 1) = I(X + 1, Y) + the sum of
// row Y's pixels 0..X, modulo 2^INTEGRAL_BITS (kernels.hpp's integral_image). The word of the
// row above comes from the integral line buffer's first line; row 0 of the integral image is
// zero and not stored, so the first row of an image adds 0. Combinational in the beat's cycle;
// the row's running sum is its one register.
module feature_extractor_integrator #(
    parameter int INTEGRAL_BITS = 28
) (
    input  logic                     clock,
    input  logic                     beat,
    input  logic                     first_column,
    input  logic                     first_row,
    input  logic [              7:0] pixel,
    input  logic [INTEGRAL_BITS-1:0] above,         // I(X + 1, Y)
    output logic [INTEGRAL_BITS-1:0] integral       // I(X + 1, Y + 1)
);
    logic [INTEGRAL_BITS-1:0] run, run_next;
    assign run_next = (first_column ? '0 : run) + INTEGRAL_BITS'(pixel);
    assign integral = (first_row ? '0 : above) + run_next;
    always_ff @(posedge clock) begin
        if (beat) run <= run_next;
    end
endmodule
