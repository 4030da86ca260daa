// A Hessian core (the paper's Figure 3): det(H) of one scale, L = 9 + 6 SCALE, from the 52x52
// window of the integral image, one pixel per beat, with the fixed-point datapath of
// docs/fixed_point.md (kernels.hpp's fixed_det: the same rounding, the same products).
//
// The window is read as columns: at a beat the integrator's word and the line buffer's 51
// words are the integral column of the beat (rows Y + 1 - k, k = 0..51, of integral column
// X + 1). Every box of the three filters spans a range of rows, so the core forms five column
// strips of the beat's column (a strip is the difference of two integral words of the column:
// Dxx's rows, Dyy's whole and middle rows, Dxy's upper and lower rows), keeps each in a
// shift register of L + 1 columns, and reads every box as the difference of two strips. A box
// sum is then (strip(x1) - strip(x0)) modulo 2^BOX_BITS: the same as kernels.hpp's
// (b[x1] - b[x0] - t[x1] + t[x0]) & mask, because a box of this window is below 2^20 (51 x 33 x
// 255 at most) and BOX_BITS = min(INTEGRAL_BITS, 20).
//
// Cycles after the beat (c0): c0 strips into their shift registers; c1 the raw responses;
// c2 the normalised responses round((D x inv_area) >> (S - F)); c3 omega x Dxy; c4 det(H).
// All rows of the window share one centre (integral rows Y - 25 - 25 .. Y - 25 + 26: the rows of
// the largest filter), the columns do not: the core takes its rightmost column from the beat,
// so its det(H) at a beat of column X is that of pixel (X - c, Y - 25), c = (L - 1) / 2, and an
// alignment shift register of 25 - c beats (at the NMS's beat, c5) gives every core pixel
// (X - 25, Y - 25) in the same cycle.
module feature_extractor_hessian_core #(
    parameter int SCALE = 0,
    parameter int INTEGRAL_BITS = 28,
    parameter int INV_AREA_SHIFT = 24,
    parameter int RESPONSE_FRAC_BITS = 8,
    parameter int OMEGA_FRAC_BITS = 10,
    parameter int OMEGA_Q = 922,  // round(omega x 2^OMEGA_FRAC_BITS), omega = 0.9
    parameter int DET_BITS = 2 * RESPONSE_FRAC_BITS + 20,
    localparam int WINDOW_ROWS = 52
) (
    input logic clock,
    input logic beat,  // c0: a pixel entered
    /* verilator lint_off UNUSEDSIGNAL */
    // word k: integral row Y + 1 - k (a core reads its filters' rows, BOX_BITS of each word)
    input logic [WINDOW_ROWS*INTEGRAL_BITS-1:0] column,
    /* verilator lint_on UNUSEDSIGNAL */
    /* verilator lint_off UNUSEDSIGNAL */
    input logic align_beat,  // c5: that beat at the NMS (scale 7 needs no alignment)
    /* verilator lint_on UNUSEDSIGNAL */
    output logic signed [DET_BITS-1:0] det  // c5: det(H) of pixel (X - 25, Y - 25)
);
    localparam int SIDE = 9 + 6 * SCALE;  // L
    localparam int LOBE = SIDE / 3;  // l
    localparam int HALF = (SIDE - 1) / 2;  // c
    localparam int XY_A0 = -HALF + (SIDE - 2 * LOBE - 1) / 2;  // Dxy's lobes [a0, a1), [b0, b1)
    localparam int XY_A1 = XY_A0 + LOBE;
    localparam int XY_B0 = XY_A1 + 1;
    localparam int XY_B1 = XY_B0 + LOBE;
    localparam int BOX_BITS = INTEGRAL_BITS < 20 ? INTEGRAL_BITS : 20;
    localparam int TAPS = SIDE + 1;  // strip columns X + 1 - d, d = 0..L
    localparam int NORM_SHIFT = INV_AREA_SHIFT - RESPONSE_FRAC_BITS;
    localparam logic [63:0] AREA = 64'(SIDE * SIDE);
    // round(2^S / L^2): L^2 is odd, so no quotient is a tie and adding (L^2 - 1) / 2 rounds.
    localparam logic [63:0] INV_AREA = ((64'd1 << INV_AREA_SHIFT) + (AREA >> 1)) / AREA;
    localparam int ALIGN = 25 - HALF;  // beats to pixel X - 25

    // Round half up, then arithmetic shift right (kernels.hpp's round_shift).
    function automatic logic signed [63:0] round_shift(input logic signed [63:0] v,
                                                       input int shift);
        if (shift > 0) round_shift = (v + (64'sd1 <<< (shift - 1))) >>> shift;
        else round_shift = v;
    endfunction

    // c0: the five strips of the beat's column into their shift registers: strips[k * TAPS + d]
    // is strip k of column X + 1 - d; strip k spans rows [y0, y1) of the centre row, integral
    // rows Y - 25 + y0 and Y - 25 + y1, words 26 - y0 and 26 - y1 of the column.
    localparam int XX = 0, YY_ALL = 1, YY_MID = 2, XY_A = 3, XY_B = 4;
    logic [BOX_BITS-1:0] strips[5*TAPS];
    for (genvar k = 0; k < 5; k++) begin : g_strip
        localparam int Y0 = k == XX ? -(LOBE - 1) : k == YY_ALL ? -HALF
                          : k == YY_MID ? -HALF + LOBE : k == XY_A ? XY_A0 : XY_B0;
        localparam int Y1 = k == XX ? LOBE : k == YY_ALL ? HALF + 1
                          : k == YY_MID ? -HALF + 2 * LOBE : k == XY_A ? XY_A1 : XY_B1;
        always_ff @(posedge clock) begin
            if (beat) begin
                strips[k*TAPS] <= column[(26-Y1)*INTEGRAL_BITS+:BOX_BITS]
                                - column[(26-Y0)*INTEGRAL_BITS+:BOX_BITS];
            end
        end
        for (genvar d = 1; d < TAPS; d++) begin : g_tap
            always_ff @(posedge clock) begin
                if (beat) strips[k*TAPS+d] <= strips[k*TAPS+d-1];
            end
        end
    end

    // c1: boxes [x0, x1) of the centre column X - c (column x of it is tap c + 1 - x).
    function automatic logic signed [31:0] box(input logic [BOX_BITS-1:0] right,
                                               input logic [BOX_BITS-1:0] left);
        logic [BOX_BITS-1:0] sum;
        sum = right - left;
        box = signed'(32'(sum));
    endfunction
    logic signed [31:0] dxx, dyy, dxy;
    always_ff @(posedge clock) begin
        dxx <= box(strips[XX*TAPS+0], strips[XX*TAPS+2*HALF+1])
            - 32'sd3 * box(strips[XX*TAPS+2*HALF+1-2*LOBE], strips[XX*TAPS+2*HALF+1-LOBE]);
        dyy <= box(strips[YY_ALL*TAPS+HALF+1-LOBE], strips[YY_ALL*TAPS+HALF+LOBE])
            - 32'sd3 * box(strips[YY_MID*TAPS+HALF+1-LOBE], strips[YY_MID*TAPS+HALF+LOBE]);
        dxy <= box(strips[XY_A*TAPS+HALF+1-XY_A1], strips[XY_A*TAPS+HALF+1-XY_A0])  // (a, a): +1
            + box(strips[XY_B*TAPS+HALF+1-XY_B1], strips[XY_B*TAPS+HALF+1-XY_B0])  // (b, b): +1
            - box(strips[XY_A*TAPS+HALF+1-XY_B1], strips[XY_A*TAPS+HALF+1-XY_B0])  // x b, y a: -1
            - box(strips[XY_B*TAPS+HALF+1-XY_A1], strips[XY_B*TAPS+HALF+1-XY_A0]);  // x a, y b: -1
    end

    // c2: the responses normalised by the area, F fraction bits.
    logic signed [63:0] xx, yy, xy;
    always_ff @(posedge clock) begin
        xx <= round_shift(64'(dxx) * signed'(INV_AREA), NORM_SHIFT);
        yy <= round_shift(64'(dyy) * signed'(INV_AREA), NORM_SHIFT);
        xy <= round_shift(64'(dxy) * signed'(INV_AREA), NORM_SHIFT);
    end

    // c3: omega x Dxy.
    logic signed [63:0] xx_3, yy_3, wxy;
    always_ff @(posedge clock) begin
        xx_3 <= xx;
        yy_3 <= yy;
        wxy <= round_shift(xy * 64'(OMEGA_Q), OMEGA_FRAC_BITS);
    end

    // c4: det(H) = Dxx Dyy - (omega Dxy)^2, 2F fraction bits; |det| < 2^(2F + 18), so DET_BITS
    // holds it (the upper bits of the 64-bit product are its sign).
    /* verilator lint_off UNUSEDSIGNAL */
    logic signed [63:0] det_full;  // the bits above DET_BITS repeat the sign
    /* verilator lint_on UNUSEDSIGNAL */
    logic signed [DET_BITS-1:0] det_4;
    assign det_full = xx_3 * yy_3 - wxy * wxy;
    always_ff @(posedge clock) det_4 <= det_full[DET_BITS-1:0];

    // c5: aligned to pixel X - 25.
    if (ALIGN == 0) begin : g_aligned
        assign det = det_4;
    end else begin : g_align
        logic signed [DET_BITS-1:0] delayed[ALIGN];  // the beat i + 1 ago
        always_ff @(posedge clock) begin
            if (align_beat) delayed[0] <= det_4;
        end
        for (genvar i = 1; i < ALIGN; i++) begin : g_delay
            always_ff @(posedge clock) begin
                if (align_beat) delayed[i] <= delayed[i-1];
            end
        end
        assign det = delayed[ALIGN-1];
    end
endmodule
