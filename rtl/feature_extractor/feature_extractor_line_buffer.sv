// The shift register of a window (the paper's Figure 2): ROWS image lines of DEPTH words, each
// line one simple dual-port block RAM (one write port, one read port with a registered output),
// cascaded: line 0 takes the stream's word, line r the word line r - 1 held for this column.
// At a beat of column `address`, output r is the word written at this column r + 1 lines ago
// (row_words[r]); the beat writes its word and the outputs' old words one line further, and
// reads the next column (`next_address`) ahead, so that the next beat finds its words in the
// output registers however many idle cycles come between (an output keeps its value while the
// port is not enabled). Every beat writes the column it reads, so each line delays exactly one
// image line: the window needs no per-line bookkeeping.
module feature_extractor_line_buffer #(
    parameter int DEPTH = 640,  // words per line (the image width)
    parameter int DATA_BITS = 28,
    parameter int ROWS = 51,
    localparam int ADDRESS_BITS = $clog2(DEPTH)
) (
    input  logic                      clock,
    input  logic                      beat,
    input  logic [  ADDRESS_BITS-1:0] address,
    input  logic [  ADDRESS_BITS-1:0] next_address,
    input  logic [     DATA_BITS-1:0] word,
    output logic [ROWS*DATA_BITS-1:0] row_words     // line r at [r*DATA_BITS +: DATA_BITS]
);
    for (genvar r = 0; r < ROWS; r++) begin : g_line
        logic [DATA_BITS-1:0] line[DEPTH];
        logic [DATA_BITS-1:0] held;
        logic [DATA_BITS-1:0] incoming;
        if (r == 0) begin : g_first
            assign incoming = word;
        end else begin : g_next
            assign incoming = row_words[(r-1)*DATA_BITS+:DATA_BITS];
        end
        always_ff @(posedge clock) begin
            if (beat) line[address] <= incoming;
        end
        always_ff @(posedge clock) begin
            if (beat) held <= line[next_address];
        end
        assign row_words[r*DATA_BITS+:DATA_BITS] = held;
    end
endmodule
