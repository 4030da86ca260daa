// One section of the multi buffer: SECTION_RECORDS records of RECORD_BITS in a simple dual-port
// block RAM (one write port, one read port with a registered output), written in the plain
// template Yosys and Vivado infer as RAMB18/RAMB36. The multi buffer's section states keep the
// write and the read ports on different sections, so the read-during-write behaviour never
// matters.
module multi_buffer_section #(
    parameter int SECTION_RECORDS = 1024,
    parameter int RECORD_BITS = 148,
    localparam int INDEX_BITS = $clog2(SECTION_RECORDS)
) (
    input logic clock,
    input logic write_enable,
    input logic [INDEX_BITS-1:0] write_index,
    input logic [RECORD_BITS-1:0] write_record,
    input logic read_enable,
    input logic [INDEX_BITS-1:0] read_index,
    output logic [RECORD_BITS-1:0] read_record
);
    logic [RECORD_BITS-1:0] records[SECTION_RECORDS];

    always_ff @(posedge clock) begin
        if (write_enable) records[write_index] <= write_record;
    end

    always_ff @(posedge clock) begin
        if (read_enable) read_record <= records[read_index];
    end
endmodule
