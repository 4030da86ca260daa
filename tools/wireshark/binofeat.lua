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
-- Versions: 1 carries the paper's 10-bit coordinates; 2 any other width c (soc.coordinate_bits,
-- 8..13), given in the flags' bits 4..7. The word is bit 63 kind, then x0, y0, x1, y1 of c bits
-- each, the 8-bit distance and 55 - 4c reserved zero bits (15 for version 1).
--
-- Fields:
--   binofeat.magic, binofeat.version, binofeat.flags, binofeat.last (flags bit 0),
--   binofeat.coordinate_bits (version 2: flags bits 4..7; version 1: 10, generated),
--   binofeat.frame, binofeat.seq, binofeat.count (result words the header announces),
--   binofeat.result (one 64-bit word, a subtree) with binofeat.kind (0 stereo, 1 trace),
--   binofeat.x0, binofeat.y0, binofeat.x1, binofeat.y1, binofeat.distance and
--   binofeat.reserved (the bits below the distance, zero).
-- Expert infos (filterable): binofeat.short, binofeat.bad_magic, binofeat.bad_version,
--   binofeat.bad_width (version 2 with a width make_payload does not write: its words are not
--   decoded), binofeat.bad_count (errors: the PC's parse_payload drops such a packet),
--   binofeat.bad_flags, binofeat.reserved_nonzero, binofeat.snapped (warnings).
--
-- Wireshark 4.0 drops the upper 32 bits of a Lua ProtoField mask, so each bit field is
-- declared on the 1..3 bytes of the word that hold it (e.g. x0 = bytes 0-1 & 0x7FE0 at 10
-- bits), once per coordinate width under the same name (a filter on binofeat.x0 sees them all).

local binofeat = Proto("binofeat", "BinoFeat results")

local kHeader = 10      -- kPayloadHeader
local kWord = 8         -- bytes per result word
local kDefaultPort = 40001
local kPaperBits = 10   -- kPaperCoordinateBits: version 1
local kMinBits, kMaxBits = 8, 13  -- kMinCoordinateBits, kMaxCoordinateBits

local kinds = { [0] = "stereo", [1] = "trace" }

local f = {
    magic = ProtoField.string("binofeat.magic", "Magic"),
    version = ProtoField.uint8("binofeat.version", "Version", base.DEC),
    flags = ProtoField.uint8("binofeat.flags", "Flags", base.HEX),
    last = ProtoField.bool("binofeat.last", "Last packet of the frame", 8, nil, 0x01),
    frame = ProtoField.uint16("binofeat.frame", "Frame", base.DEC),
    seq = ProtoField.uint16("binofeat.seq", "Packet sequence within the frame", base.DEC),
    count = ProtoField.uint16("binofeat.count", "Result count", base.DEC),
    coordinate_bits = ProtoField.uint8("binofeat.coordinate_bits", "Coordinate bits", base.DEC,
                                       nil, 0xF0),
    coordinate_bits_v1 = ProtoField.uint8("binofeat.coordinate_bits", "Coordinate bits",
                                          base.DEC),
    result = ProtoField.uint64("binofeat.result", "Result word", base.HEX),
    kind = ProtoField.uint8("binofeat.kind", "Kind", base.DEC, kinds, 0x80),  -- byte 0
}
local fields = { f.magic, f.version, f.flags, f.last, f.coordinate_bits, f.coordinate_bits_v1,
                 f.frame, f.seq, f.count, f.result, f.kind }

-- A field of `bits` bits at `at` bits from the word's top (bit 63 is 0), declared on the bytes
-- that hold it: { field, first byte, bytes }. With 10-bit coordinates (version 1):
-- x0 bytes 0-1 & 0x7FE0, y0 1-2 & 0x1FF8, x1 2-3 & 0x07FE, y1 3-5 & 0x01FF80, distance 5-6 &
-- 0x7F80, reserved 6-7 & 0x7FFF.
local unsigned = { ProtoField.uint8, ProtoField.uint16, ProtoField.uint24, ProtoField.uint32 }
local function word_field(name, label, at, bits, display)
    local first = math.floor(at / 8)
    local last = math.floor((at + bits - 1) / 8)
    local shift = (last + 1) * 8 - (at + bits)
    local mask = (2 ^ bits - 1) * 2 ^ shift
    local field = unsigned[last - first + 1]("binofeat." .. name, label, display, nil, mask)
    table.insert(fields, field)
    return { field = field, first = first, bytes = last - first + 1, at = at, bits = bits }
end

-- layouts[c]: the word's fields with c-bit coordinates, and where its reserved bits start.
local layouts = {}
for c = kMinBits, kMaxBits do
    local layout = {}
    local at = 1
    for _, name in ipairs({ "x0", "y0", "x1", "y1" }) do
        layout[name] = word_field(name, name, at, c, base.DEC)
        at = at + c
    end
    layout.distance = word_field("distance", "Distance", at, 8, base.DEC)
    layout.reserved = word_field("reserved", "Reserved", at + 8, 64 - at - 8, base.HEX)
    layouts[c] = layout
end
binofeat.fields = fields

local e = {
    short = ProtoExpert.new("binofeat.short", "Payload shorter than the 10-byte header",
                            expert.group.MALFORMED, expert.severity.ERROR),
    bad_magic = ProtoExpert.new("binofeat.bad_magic", "Magic is not \"BF\"",
                                expert.group.MALFORMED, expert.severity.ERROR),
    bad_version = ProtoExpert.new("binofeat.bad_version", "Unknown version (1 and 2 are defined)",
                                  expert.group.MALFORMED, expert.severity.ERROR),
    bad_width = ProtoExpert.new("binofeat.bad_width",
                                "Version 2 with a coordinate width other than 8, 9, 11, 12 or 13",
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
binofeat.experts = { e.short, e.bad_magic, e.bad_version, e.bad_width, e.bad_count, e.bad_flags,
                     e.reserved, e.snapped }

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
    local version = tvb(2, 1):uint()
    local version_item = root:add(f.version, tvb(2, 1))
    if version ~= 1 and version ~= 2 then version_item:add_proto_expert_info(e.bad_version) end
    local flags_item = root:add(f.flags, tvb(3, 1))
    flags_item:add(f.last, tvb(3, 1))
    local flags = tvb(3, 1):uint()
    -- Version 2 defines the width nibble besides "last"; an unknown version is read as 1.
    local c = kPaperBits
    local undefined = 0xFE
    if version == 2 then
        c = bit32.rshift(flags, 4)
        undefined = 0x0E
        local width_item = flags_item:add(f.coordinate_bits, tvb(3, 1))
        if c < kMinBits or c > kMaxBits or c == kPaperBits then
            width_item:add_proto_expert_info(e.bad_width, string.format(
                "Version 2 with %d-bit coordinates (8, 9, 11, 12 or 13): results not decoded", c))
        end
    else
        root:add(f.coordinate_bits_v1, tvb(2, 1), kPaperBits):set_generated()
    end
    local layout = layouts[c]
    if version == 2 and c == kPaperBits then layout = nil end
    if bit32.band(flags, undefined) ~= 0 then flags_item:add_proto_expert_info(e.bad_flags) end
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
    if layout == nil then shown = 0 end  -- no layout for this width: nothing to decode
    local function add(sub, w, field) return sub:add(field.field, w(field.first, field.bytes)) end
    local function value(w, field) return w:bitfield(field.at, field.bits) end
    for i = 0, shown - 1 do
        local off = kHeader + kWord * i
        if off + kWord > captured then break end
        local w = tvb(off, kWord)
        local kind = w:bitfield(0, 1)
        local sub = root:add(f.result, w)
        sub:set_text(string.format("Result %d: 0x%s %s (%d,%d) -> (%d,%d) distance %d", i,
                                   w:uint64():tohex(), kinds[kind], value(w, layout.x0),
                                   value(w, layout.y0), value(w, layout.x1), value(w, layout.y1),
                                   value(w, layout.distance)))
        sub:add(f.kind, w(0, 1))
        for _, name in ipairs({ "x0", "y0", "x1", "y1", "distance" }) do
            add(sub, w, layout[name])
        end
        local reserved_item = add(sub, w, layout.reserved)
        if value(w, layout.reserved) ~= 0 then
            if c == kPaperBits then
                reserved_item:add_proto_expert_info(e.reserved)
            else
                reserved_item:add_proto_expert_info(e.reserved, string.format(
                    "Reserved bits %d..0 are not zero", layout.reserved.bits - 1))
            end
        end
        decoded = decoded + 1
    end
    if decoded < shown then
        root:add_proto_expert_info(e.snapped, string.format(
            "Only %d of %d bytes captured: %d of %d results decoded", captured, wire, decoded,
            shown))
    end

    pinfo.cols.info = string.format("Frame %d, packet %d%s, %d result%s%s%s", frame, seq,
                                    bit32.band(flags, 1) ~= 0 and " (last)" or "", count,
                                    count == 1 and "" or "s",
                                    version == 2 and string.format(", %d-bit coordinates", c)
                                        or "",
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
