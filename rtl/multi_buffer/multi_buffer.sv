// The multi buffer (the paper's Figure 5): a ring of five sections of key-point records, each in
// its own block RAM, with an explicit state per section (free, writing, full, reading).
//
// Write side (the feature extractor, fe2mb): an image acquires the next free section in ring
// order (acquire_valid/acquire_ready; acquire_section names it), writes its records one per
// cycle into the section's next slot (a record past SECTION_RECORDS is not written: the writer
// counts it as dropped) and closes the section (close_valid), which makes it full.
//
// Read side (the match executor, mb2me): frame_valid says that the next frame's left image (and,
// when binocular, its right image) is full; frame_left_section, frame_right_section and
// frame_previous_section are its RL, RR and RP (the previous frame's left section, valid when
// frame_has_previous), with their record counts. frame_take makes RL and RR reading; RL stays
// reading after the frame, as the next frame's RP. The executor frees the sections it names on
// release_previous / release_right (the TLM model's release(rp), release(rr)). Three read ports
// (RL, RR, RP) each address a section and a record; the record arrives in the next cycle.
module multi_buffer #(
    parameter int SECTION_RECORDS = 1024,
    parameter int COORDINATE_BITS = 10,
    parameter int DESCRIPTOR_BITS = 128,
    parameter int FRAME_TAG_BITS = 4,  // low bits of the frame number: at most 3 frames are live
    localparam int RECORD_BITS = DESCRIPTOR_BITS + 2 * COORDINATE_BITS,
    localparam int SECTIONS = 5,
    localparam int SECTION_BITS = 3,
    localparam int INDEX_BITS = $clog2(SECTION_RECORDS),
    localparam int COUNT_BITS = $clog2(SECTION_RECORDS + 1)
) (
    input logic clock,
    input logic reset,
    input logic binocular,

    input  logic                      acquire_valid,
    input  logic                      acquire_camera,  // 0 left, 1 right
    input  logic [FRAME_TAG_BITS-1:0] acquire_frame,
    output logic                      acquire_ready,
    output logic [  SECTION_BITS-1:0] acquire_section,
    input  logic                      write_valid,
    input  logic [  SECTION_BITS-1:0] write_section,
    input  logic [   RECORD_BITS-1:0] write_record,
    input  logic                      close_valid,
    input  logic [  SECTION_BITS-1:0] close_section,

    output logic                    frame_valid,
    output logic [SECTION_BITS-1:0] frame_left_section,
    output logic [SECTION_BITS-1:0] frame_right_section,
    output logic [SECTION_BITS-1:0] frame_previous_section,
    output logic                    frame_has_previous,
    output logic [  COUNT_BITS-1:0] frame_left_count,
    output logic [  COUNT_BITS-1:0] frame_right_count,
    output logic [  COUNT_BITS-1:0] frame_previous_count,
    input  logic                    frame_take,
    input  logic                    release_previous,
    input  logic [SECTION_BITS-1:0] release_previous_section,
    input  logic                    release_right,
    input  logic [SECTION_BITS-1:0] release_right_section,

    input  logic                    rl_read_enable,
    input  logic [SECTION_BITS-1:0] rl_read_section,
    input  logic [  INDEX_BITS-1:0] rl_read_index,
    output logic [ RECORD_BITS-1:0] rl_read_record,
    input  logic                    rr_read_enable,
    input  logic [SECTION_BITS-1:0] rr_read_section,
    input  logic [  INDEX_BITS-1:0] rr_read_index,
    output logic [ RECORD_BITS-1:0] rr_read_record,
    input  logic                    rp_read_enable,
    input  logic [SECTION_BITS-1:0] rp_read_section,
    input  logic [  INDEX_BITS-1:0] rp_read_index,
    output logic [ RECORD_BITS-1:0] rp_read_record,

    output logic [2*SECTIONS-1:0] section_states,  // section s at [2s+1:2s], encoding below
    output logic [COUNT_BITS*SECTIONS-1:0] section_counts
);
    localparam logic [1:0] FREE = 2'd0, WRITING = 2'd1, FULL = 2'd2, READING = 2'd3;

    logic [1:0] state[SECTIONS];
    logic camera[SECTIONS];
    logic [FRAME_TAG_BITS-1:0] frame_tag[SECTIONS];
    logic [COUNT_BITS-1:0] count[SECTIONS];
    logic [SECTION_BITS-1:0] ring_next;
    logic [FRAME_TAG_BITS-1:0] match_frame;  // the frame the executor takes next
    logic matched_one;  // a frame has been taken: its left section is the next RP
    logic [SECTION_BITS-1:0] last_left;

    function automatic logic [SECTION_BITS-1:0] ring_add(input logic [SECTION_BITS-1:0] s,
                                                         input logic [SECTION_BITS-1:0] step);
        logic [SECTION_BITS:0] sum;
        sum = {1'b0, s} + {1'b0, step};
        ring_add = sum >= (SECTION_BITS + 1)'(SECTIONS) ? SECTION_BITS'(sum - (SECTION_BITS + 1)'(SECTIONS)) :
            SECTION_BITS'(sum);
    endfunction

    // The first free section from the ring pointer.
    always_comb begin
        acquire_ready   = 1'b0;
        acquire_section = '0;
        for (int i = SECTIONS - 1; i >= 0; i--) begin
            if (state[ring_add(ring_next, SECTION_BITS'(i))] == FREE) begin
                acquire_ready   = 1'b1;
                acquire_section = ring_add(ring_next, SECTION_BITS'(i));
            end
        end
    end

    // The next frame's full sections.
    logic left_found, right_found;
    always_comb begin
        left_found = 1'b0;
        right_found = 1'b0;
        frame_left_section = '0;
        frame_right_section = '0;
        for (int s = 0; s < SECTIONS; s++) begin
            if (state[s] == FULL && frame_tag[s] == match_frame) begin
                if (!camera[s]) begin
                    left_found = 1'b1;
                    frame_left_section = SECTION_BITS'(s);
                end else begin
                    right_found = 1'b1;
                    frame_right_section = SECTION_BITS'(s);
                end
            end
        end
        frame_valid = left_found && (right_found || !binocular);
        frame_previous_section = last_left;
        frame_has_previous = matched_one;
        frame_left_count = count[frame_left_section];
        frame_right_count = binocular ? count[frame_right_section] : '0;
        frame_previous_count = matched_one ? count[last_left] : '0;
    end

    always_ff @(posedge clock) begin
        if (reset) begin
            for (int s = 0; s < SECTIONS; s++) begin
                state[s] <= FREE;
                camera[s] <= 1'b0;
                frame_tag[s] <= '0;
                count[s] <= '0;
            end
            ring_next <= '0;
            match_frame <= '0;
            matched_one <= 1'b0;
            last_left <= '0;
        end else begin
            if (acquire_valid && acquire_ready) begin
                state[acquire_section] <= WRITING;
                camera[acquire_section] <= acquire_camera;
                frame_tag[acquire_section] <= acquire_frame;
                count[acquire_section] <= '0;
                ring_next <= ring_add(acquire_section, SECTION_BITS'(1));
            end
            if (write_valid && state[write_section] == WRITING &&
                count[write_section] < COUNT_BITS'(SECTION_RECORDS))
                count[write_section] <= count[write_section] + 1'b1;
            if (close_valid && state[close_section] == WRITING) state[close_section] <= FULL;
            if (release_previous) state[release_previous_section] <= FREE;
            if (release_right) state[release_right_section] <= FREE;
            if (frame_take && frame_valid) begin
                state[frame_left_section] <= READING;
                if (binocular) state[frame_right_section] <= READING;
                last_left <= frame_left_section;
                matched_one <= 1'b1;
                match_frame <= match_frame + 1'b1;
            end
        end
    end

    // Each section's read port serves whichever reader names it.
    logic [RECORD_BITS-1:0] section_record[SECTIONS];
    for (genvar s = 0; s < SECTIONS; s++) begin : g_section
        logic read_enable;
        logic [INDEX_BITS-1:0] read_index;
        always_comb begin
            read_enable = 1'b1;
            if (rl_read_enable && rl_read_section == SECTION_BITS'(s)) read_index = rl_read_index;
            else if (rr_read_enable && rr_read_section == SECTION_BITS'(s))
                read_index = rr_read_index;
            else if (rp_read_enable && rp_read_section == SECTION_BITS'(s))
                read_index = rp_read_index;
            else begin
                read_enable = 1'b0;
                read_index  = rl_read_index;
            end
        end
        multi_buffer_section #(
            .SECTION_RECORDS(SECTION_RECORDS),
            .RECORD_BITS(RECORD_BITS)
        ) section (
            .clock(clock),
            .write_enable(write_valid && write_section == SECTION_BITS'(s) && state[s] == WRITING &&
                          count[s] < COUNT_BITS'(SECTION_RECORDS)),
            .write_index(count[s][INDEX_BITS-1:0]),
            .write_record(write_record),
            .read_enable(read_enable),
            .read_index(read_index),
            .read_record(section_record[s])
        );
        assign section_states[2*s+:2] = state[s];
        assign section_counts[COUNT_BITS*s+:COUNT_BITS] = count[s];
    end

    // The record arrives a cycle after its address: the reader's section is delayed with it.
    logic [SECTION_BITS-1:0] rl_section_delayed, rr_section_delayed, rp_section_delayed;
    always_ff @(posedge clock) begin
        if (rl_read_enable) rl_section_delayed <= rl_read_section;
        if (rr_read_enable) rr_section_delayed <= rr_read_section;
        if (rp_read_enable) rp_section_delayed <= rp_read_section;
    end
    assign rl_read_record = section_record[rl_section_delayed];
    assign rr_read_record = section_record[rr_section_delayed];
    assign rp_read_record = section_record[rp_section_delayed];
endmodule
