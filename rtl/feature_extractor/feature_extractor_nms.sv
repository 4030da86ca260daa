// The 3x3 window of det(H) and the non-maximum suppression with the threshold (the paper's
// Figure 3, algorithm.md "Detection"). The window's shift register is two block-RAM lines of
// det(H) per scale (one line buffer eight scales wide) and the line entering: at a beat (c5)
// the column of pixel X - 25 of rows Y - 25, Y - 26, Y - 27 enters three column registers per
// scale, so in c6 the window is centred on pixel (X - 26, Y - 26). A pixel is a key point when,
// at one of the scales 1..6 (the ones with both neighbours), det(H) is strictly above the
// threshold and strictly above its 26 neighbours, and every window of the extractor fits
// (x in [28, W - 29], y in [28, H - 29]). A pixel that is a maximum at several scales is one key
// point (one flag; the scale with the largest det(H) is the golden extractor's, not part of
// the record). The flag is registered: valid in c7.
module feature_extractor_nms #(
    parameter int WIDTH = 640,
    parameter int HEIGHT = 480,
    parameter int DET_BITS = 36,
    parameter bit OBSERVE = 1'b0,  // drive scale and det (the co-simulation's observation port)
    localparam int SCALES = 8,
    localparam int COLUMN_BITS = $clog2(WIDTH),
    localparam int ROW_BITS = $clog2(HEIGHT)
) (
    input logic clock,
    input logic beat,  // c5
    input logic [COLUMN_BITS-1:0] address,  // c5: the beat's column X
    input logic [COLUMN_BITS-1:0] next_address,
    input logic [SCALES*DET_BITS-1:0] det,  // c5: pixel (X - 25, Y - 25), scale s at s*DET_BITS
    input logic signed [63:0] threshold,  // round(threshold x 2^(2F)), a register
    input logic [COLUMN_BITS-1:0] column,  // c6: the beat's X
    input logic [ROW_BITS-1:0] row,  // c6: the beat's Y
    output logic flag,  // c7: pixel (X - 26, Y - 26) of the beat is a key point
    // c7, with OBSERVE: the key point's scale (the largest det(H) among the scales where it is a
    // maximum; the lowest of equal ones) and det(H) there; 0 without.
    output logic [2:0] scale,
    output logic signed [DET_BITS-1:0] det_at_scale
);
    localparam int BORDER = 28;
    localparam int REACH = 26;  // the window's centre is pixel (X - 26, Y - 26)

    logic [2*SCALES*DET_BITS-1:0] above;  // line 0: row Y - 26, line 1: row Y - 27
    feature_extractor_line_buffer #(
        .DEPTH(WIDTH),
        .DATA_BITS(SCALES * DET_BITS),
        .ROWS(2)
    ) u_det_lines (
        .clock(clock),
        .beat(beat),
        .address(address),
        .next_address(next_address),
        .word(det),
        .row_words(above)
    );

    // window[(s * 3 + r) * 3 + d]: scale s, row Y - 25 - r, column X - 25 - d of the last beat.
    logic signed [DET_BITS-1:0] window[SCALES*9];
    for (genvar s = 0; s < SCALES; s++) begin : g_scale
        for (genvar r = 0; r < 3; r++) begin : g_row
            logic [DET_BITS-1:0] entering;  // row r of column X - 25
            if (r == 0) begin : g_entering
                assign entering = det[s*DET_BITS+:DET_BITS];
            end else begin : g_stored
                assign entering = above[((r-1)*SCALES+s)*DET_BITS+:DET_BITS];
            end
            always_ff @(posedge clock) begin
                if (beat) begin
                    window[(s*3+r)*3] <= entering;
                    window[(s*3+r)*3+1] <= window[(s*3+r)*3];
                    window[(s*3+r)*3+2] <= window[(s*3+r)*3+1];
                end
            end
        end
    end

    // c6: the suppression at scales 1..6.
    logic [SCALES-1:0] maximum;
    always_comb begin
        maximum = '0;
        for (int s = 1; s < SCALES - 1; s++) begin
            maximum[s] = 64'(window[s*9+4]) > threshold;
            for (int n = s - 1; n <= s + 1; n++) begin
                for (int i = 0; i < 9; i++) begin
                    if (n != s || i != 4) begin
                        maximum[s] = maximum[s] & (window[s*9+4] > window[n*9+i]);
                    end
                end
            end
        end
    end
    logic within_border;
    assign within_border = column >= COLUMN_BITS'(BORDER + REACH)
                        && column <= COLUMN_BITS'(WIDTH - 1 - BORDER + REACH)
                        && row >= ROW_BITS'(BORDER + REACH) && row <= ROW_BITS'(HEIGHT - 1 - BORDER + REACH);
    always_ff @(posedge clock) flag <= within_border && maximum != '0;
    if (OBSERVE) begin : g_observe
        logic [2:0] best_scale;
        logic signed [DET_BITS-1:0] best;
        always_comb begin
            best_scale = '0;
            best = '0;
            for (int s = 1; s < SCALES - 1; s++) begin
                if (maximum[s] && (best_scale == '0 || window[s*9+4] > best)) begin
                    best_scale = 3'(s);
                    best = window[s*9+4];
                end
            end
        end
        always_ff @(posedge clock) begin
            scale <= best_scale;
            det_at_scale <= best;
        end
    end else begin : g_no_observe
        assign scale = '0;
        assign det_at_scale = '0;
    end
endmodule
