-- binofeat.lua: a Wireshark/tshark dissector for the UDP payload the BinoFeat SoC sends to
-- the PC (src/io/results.hpp, src/io/results.cpp; bytes in docs/formats.md, "ethernet.pcap").
--
-- Registered on UDP port 40001 (kUdpDstPort; the source port is 40000). The port is a
-- preference (Edit > Preferences > Protocols > BINOFEAT, tshark -o binofeat.udp_port:N); or
-- use "Decode As... > UDP port > BINOFEAT" (tshark -d udp.port==N,binofeat).
--
-- tshark (needs a tshark built with Lua: `tshark -v | grep -i lua` says "with Lua 5.x"):
--   tshark -X lua_script:tools/wireshark/binofeat.lua -r out/ethernet.pcap -T fields -e binofeat.count
--   tshark -X lua_script:tools/wireshark/binofeat.lua -r out/ethernet.pcap -O binofeat -V
--   tshark -X lua_script:tools/wireshark/binofeat.lua -r out/ethernet.pcap -Y 'binofeat.last == 1'
--   tshark -X lua_script:tools/wireshark/binofeat.lua -r out/ethernet.pcap -Y 'binofeat.kind == 1 && binofeat.distance > 10'
--   tshark -X lua_script:tools/wireshark/binofeat.lua -r out/ethernet.pcap -z expert -q
-- Wireshark GUI: copy this file into the personal Lua plugins folder (Help > About Wireshark >
-- Folders > "Personal Lua Plugins", on Linux ~/.local/lib/wireshark/plugins/), then restart
-- Wireshark or use Analyze > Reload Lua Plugins (Ctrl+Shift+L); or start it with
--   wireshark -X lua_script:tools/wireshark/binofeat.lua out/ethernet.pcap
--
-- Fields:
--   binofeat.magic, binofeat.version, binofeat.flags, binofeat.last (flags bit 0),
--   binofeat.frame, binofeat.seq, binofeat.count (result words the header announces),
--   binofeat.result (one 64-bit word, a subtree) with binofeat.kind (0 stereo, 1 trace),
--   binofeat.x0, binofeat.y0, binofeat.x1, binofeat.y1, binofeat.distance and
--   binofeat.reserved (bits 14..0, zero).
-- Expert infos (filterable): binofeat.short, binofeat.bad_magic, binofeat.bad_version,
--   binofeat.bad_count (errors: the PC's parse_payload drops such a packet),
--   binofeat.bad_flags, binofeat.reserved_nonzero, binofeat.snapped (warnings).
--
-- Wireshark 4.0 drops the upper 32 bits of a Lua ProtoField mask, so each bit field is
-- declared on the 1..3 bytes of the word that hold it (e.g. x0 = bytes 0-1 & 0x7FE0).

local binofeat = Proto("binofeat", "BinoFeat results")

local kHeader = 10      -- kPayloadHeader
local kWord = 8         -- bytes per result word
local kDefaultPort = 40001

local kinds = { [0] = "stereo", [1] = "trace" }

local f = {
    magic = ProtoField.string("binofeat.magic", "Magic"),
    version = ProtoField.uint8("binofeat.version", "Version", base.DEC),
    flags = ProtoField.uint8("binofeat.flags", "Flags", base.HEX),
    last = ProtoField.bool("binofeat.last", "Last packet of the frame", 8, nil, 0x01),
    frame = ProtoField.uint16("binofeat.frame", "Frame", base.DEC),
    seq = ProtoField.uint16("binofeat.seq", "Packet sequence within the frame", base.DEC),
    count = ProtoField.uint16("binofeat.count", "Result count", base.DEC),
    result = ProtoField.uint64("binofeat.result", "Result word", base.HEX),
    -- word bit 63 | 62..53 | 52..43 | 42..33 | 32..23 | 22..15 | 14..0
    kind = ProtoField.uint8("binofeat.kind", "Kind", base.DEC, kinds, 0x80),           -- byte 0
    x0 = ProtoField.uint16("binofeat.x0", "x0", base.DEC, nil, 0x7FE0),                -- bytes 0-1
    y0 = ProtoField.uint16("binofeat.y0", "y0", base.DEC, nil, 0x1FF8),                -- bytes 1-2
    x1 = ProtoField.uint16("binofeat.x1", "x1", base.DEC, nil, 0x07FE),                -- bytes 2-3
    y1 = ProtoField.uint24("binofeat.y1", "y1", base.DEC, nil, 0x01FF80),              -- bytes 3-5
    distance = ProtoField.uint16("binofeat.distance", "Distance", base.DEC, nil, 0x7F80), -- bytes 5-6
    reserved = ProtoField.uint16("binofeat.reserved", "Reserved", base.HEX, nil, 0x7FFF), -- bytes 6-7
}
binofeat.fields = { f.magic, f.version, f.flags, f.last, f.frame, f.seq, f.count, f.result,
                    f.kind, f.x0, f.y0, f.x1, f.y1, f.distance, f.reserved }

local e = {
    short = ProtoExpert.new("binofeat.short", "Payload shorter than the 10-byte header",
                            expert.group.MALFORMED, expert.severity.ERROR),
    bad_magic = ProtoExpert.new("binofeat.bad_magic", "Magic is not \"BF\"",
                                expert.group.MALFORMED, expert.severity.ERROR),
    bad_version = ProtoExpert.new("binofeat.bad_version", "Unknown version (only 1 is defined)",
                                  expert.group.MALFORMED, expert.severity.ERROR),
    bad_count = ProtoExpert.new("binofeat.bad_count", "Count does not fit the payload length",
                                expert.group.MALFORMED, expert.severity.ERROR),
    bad_flags = ProtoExpert.new("binofeat.bad_flags", "Undefined flag bits set",
                                expert.group.PROTOCOL, expert.severity.WARN),
    reserved = ProtoExpert.new("binofeat.reserved_nonzero", "Reserved bits 14..0 are not zero",
                               expert.group.PROTOCOL, expert.severity.WARN),
    snapped = ProtoExpert.new("binofeat.snapped", "Packet cut short by the capture's snap length",
                              expert.group.UNDECODED, expert.severity.WARN),
}
binofeat.experts = { e.short, e.bad_magic, e.bad_version, e.bad_count, e.bad_flags, e.reserved,
                     e.snapped }

binofeat.prefs.udp_port = Pref.uint("UDP port", kDefaultPort,
                                    "UDP port of the results (the model's kUdpDstPort, 40001)")

-- Everything below reads only captured bytes (tvb:len()); the lengths the checks use are the
-- ones on the wire (tvb:reported_len()), so a snapped capture is not called malformed.
function binofeat.dissector(tvb, pinfo, tree)
    local wire = tvb:reported_len()
    local captured = tvb:len()
    pinfo.cols.protocol = "BinoFeat"
    local root = tree:add(binofeat, tvb())

    if wire < kHeader then
        root:add_proto_expert_info(e.short, string.format(
            "Payload of %d bytes is shorter than the %d-byte header", wire, kHeader))
        pinfo.cols.info = string.format("Malformed BinoFeat payload (%d bytes)", wire)
        return captured
    end
    if captured < kHeader then
        root:add_proto_expert_info(e.snapped, string.format(
            "Only %d of %d bytes captured: the header is incomplete", captured, wire))
        pinfo.cols.info = "BinoFeat payload (header not captured)"
        return captured
    end

    local magic = tvb(0, 2)
    local magic_item = root:add(f.magic, magic)
    if magic:string() ~= "BF" then magic_item:add_proto_expert_info(e.bad_magic) end
    local version_item = root:add(f.version, tvb(2, 1))
    if tvb(2, 1):uint() ~= 1 then version_item:add_proto_expert_info(e.bad_version) end
    local flags_item = root:add(f.flags, tvb(3, 1))
    flags_item:add(f.last, tvb(3, 1))
    local flags = tvb(3, 1):uint()
    if bit32.band(flags, 0xFE) ~= 0 then flags_item:add_proto_expert_info(e.bad_flags) end
    local frame = tvb(4, 2):uint()
    local seq = tvb(6, 2):uint()
    local count = tvb(8, 2):uint()
    root:add(f.frame, tvb(4, 2))
    root:add(f.seq, tvb(6, 2))
    local count_item = root:add(f.count, tvb(8, 2))

    local room = math.floor((wire - kHeader) / kWord)  -- whole words on the wire
    local expected = kHeader + kWord * count
    local shown = math.min(count, room)
    if expected ~= wire then
        if count > room then
            count_item:add_proto_expert_info(e.bad_count, string.format(
                "Count %d needs %d bytes, the payload has %d (room for %d words)",
                count, expected, wire, room))
        else
            count_item:add_proto_expert_info(e.bad_count, string.format(
                "Count %d needs %d bytes, the payload has %d (%d bytes after the last word)",
                count, expected, wire, wire - expected))
        end
    end

    local decoded = 0
    for i = 0, shown - 1 do
        local off = kHeader + kWord * i
        if off + kWord > captured then break end
        local w = tvb(off, kWord)
        local kind = w:bitfield(0, 1)
        local x0, y0 = w:bitfield(1, 10), w:bitfield(11, 10)
        local x1, y1 = w:bitfield(21, 10), w:bitfield(31, 10)
        local distance = w:bitfield(41, 8)
        local sub = root:add(f.result, w)
        sub:set_text(string.format("Result %d: 0x%s %s (%d,%d) -> (%d,%d) distance %d", i,
                                   w:uint64():tohex(), kinds[kind], x0, y0, x1, y1, distance))
        sub:add(f.kind, w(0, 1))
        sub:add(f.x0, w(0, 2))
        sub:add(f.y0, w(1, 2))
        sub:add(f.x1, w(2, 2))
        sub:add(f.y1, w(3, 3))
        sub:add(f.distance, w(5, 2))
        local reserved_item = sub:add(f.reserved, w(6, 2))
        if w:bitfield(49, 15) ~= 0 then reserved_item:add_proto_expert_info(e.reserved) end
        decoded = decoded + 1
    end
    if decoded < shown then
        root:add_proto_expert_info(e.snapped, string.format(
            "Only %d of %d bytes captured: %d of %d results decoded", captured, wire, decoded,
            shown))
    end

    pinfo.cols.info = string.format("Frame %d, packet %d%s, %d result%s%s", frame, seq,
                                    bit32.band(flags, 1) ~= 0 and " (last)" or "", count,
                                    count == 1 and "" or "s",
                                    expected ~= wire and " [bad count]" or "")
    root:append_text(string.format(", Frame %d, Seq %d, Count %d", frame, seq, count))
    return captured
end

local udp_port = DissectorTable.get("udp.port")
local registered_port = binofeat.prefs.udp_port
udp_port:add(registered_port, binofeat)
udp_port:add_for_decode_as(binofeat)

function binofeat.prefs_changed()
    if binofeat.prefs.udp_port ~= registered_port then
        if registered_port ~= 0 then udp_port:remove(registered_port, binofeat) end
        registered_port = binofeat.prefs.udp_port
        if registered_port ~= 0 then udp_port:add(registered_port, binofeat) end
    end
end
