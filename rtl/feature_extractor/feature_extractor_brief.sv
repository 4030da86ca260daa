// BRIEF-128 (algorithm.md "Description"): the 49x49 window of box-smoothed samples and the 128
// compare modules of the paper's Figure 3. The window's shift register is 48 block-RAM lines of
// smoothed samples and the line entering; at a beat (c7) the column of pixel X - 4 of rows
// Y - 4 - k, k = 0..48, enters the window's registers, so in c8 the window is centred on pixel
// (X - 28, Y - 28): descriptor bit 127 - i is 1 when sample (x1, y1) of pair i is greater than
// sample (x2, y2) (pair 0 the most significant bit). The registers a pattern never reads are
// left for synthesis to remove.
module feature_extractor_brief #(
    parameter int WIDTH = 640,
    parameter int SMOOTH_BITS = 15,
    parameter logic [128*24-1:0] BRIEF_PATTERN = '0,
    localparam int COLUMN_BITS = $clog2(WIDTH),
    localparam int SIDE = 49,
    localparam int RADIUS = SIDE / 2
) (
    input logic clock,
    input logic beat,  // c7
    input logic [COLUMN_BITS-1:0] address,  // c7: the beat's column X
    input logic [COLUMN_BITS-1:0] next_address,
    input logic [SMOOTH_BITS-1:0] smoothed,  // c7: sample (X - 4, Y - 4)
    output logic [127:0] descriptor  // c8: of pixel (X - 28, Y - 28)
);
    logic [(SIDE-1)*SMOOTH_BITS-1:0] above;  // line r: row Y - 5 - r
    feature_extractor_line_buffer #(
        .DEPTH(WIDTH),
        .DATA_BITS(SMOOTH_BITS),
        .ROWS(SIDE - 1)
    ) u_smoothed_lines (
        .clock(clock),
        .beat(beat),
        .address(address),
        .next_address(next_address),
        .word(smoothed),
        .row_words(above)
    );

    // window[k * SIDE + d]: sample (X - 4 - d, Y - 4 - k) of the last beat.
    logic [SMOOTH_BITS-1:0] window[SIDE*SIDE];
    for (genvar k = 0; k < SIDE; k++) begin : g_row
        logic [SMOOTH_BITS-1:0] incoming;
        if (k == 0) begin : g_entering
            assign incoming = smoothed;
        end else begin : g_stored
            assign incoming = above[(k-1)*SMOOTH_BITS+:SMOOTH_BITS];
        end
        always_ff @(posedge clock) begin
            if (beat) window[k*SIDE] <= incoming;
        end
        for (genvar d = 1; d < SIDE; d++) begin : g_column
            always_ff @(posedge clock) begin
                if (beat) window[k*SIDE+d] <= window[k*SIDE+d-1];
            end
        end
    end

    // Offset (x, y) from the centre is window[(RADIUS - y) * SIDE + RADIUS - x].
    for (genvar i = 0; i < 128; i++) begin : g_compare
        localparam logic [23:0] PAIR = BRIEF_PATTERN[(127-i)*24+:24];
        localparam int X1 = 32'($signed(PAIR[23:18]));
        localparam int Y1 = 32'($signed(PAIR[17:12]));
        localparam int X2 = 32'($signed(PAIR[11:6]));
        localparam int Y2 = 32'($signed(PAIR[5:0]));
        assign descriptor[127-i] = window[(RADIUS-Y1)*SIDE+RADIUS-X1]
                                 > window[(RADIUS-Y2)*SIDE+RADIUS-X2];
    end
endmodule
