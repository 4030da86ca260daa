// How match results leave the chip: the 64-bit result word (Tx FIFO, DDR, UDP payload), the
// UDP payload of a packet, the UDP/IPv4/Ethernet framing and a pcap file. docs/formats.md
// describes the bytes.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "algorithm/match.hpp"

namespace binofeat {

// The result word of `coordinate_bits` c (soc.coordinate_bits, kMinCoordinateBits..
// kMaxCoordinateBits): bit 63 kind (0 stereo, 1 trace), then x0, y0, x1, y1 of c bits each from
// bit 62 down, then the 8-bit distance, then result_reserved_bits(c) zero bits. The paper's c = 10:
// 62..53 x0 | 52..43 y0 | 42..33 x1 | 32..23 y1 | 22..15 distance | 14..0 zero. The frame number
// travels in the packet header.
std::uint64_t pack_result(const Match& m, int coordinate_bits);
Match unpack_result(std::uint64_t word, int frame, int coordinate_bits);
constexpr int result_reserved_bits(int coordinate_bits) {
    return 63 - 4 * coordinate_bits - 8;
}

// Payload: "BF" magic, version, flags (bit 0: last packet of the frame), frame (u16), sequence
// of the packet within the frame (u16), count (u16), then count big-endian words. Version 1
// carries the paper's 10-bit coordinates; any other width is version 2, with the coordinate bits
// in the flags' bits 4..7 (so that a receiver of version 1 refuses words it would misread).
constexpr std::size_t kPayloadHeader = 10;
std::vector<std::uint8_t> make_payload(int frame, int sequence, bool last,
                                       const std::uint64_t* words, std::size_t count,
                                       int coordinate_bits);
struct PayloadView {
    int frame = 0, sequence = 0, count = 0;
    bool last = false;
    int coordinate_bits = kPaperCoordinateBits;  // of the words: 10 in version 1
    std::vector<std::uint64_t> words;
};
// Parses a payload; returns false when it is not one of ours: a version other than 1 and 2, or a
// version 2 whose width make_payload would not write (outside kMinCoordinateBits..
// kMaxCoordinateBits, or 10, which is version 1's).
bool parse_payload(const std::uint8_t* data, std::size_t size, PayloadView& out);

// An Ethernet II frame carrying a UDP/IPv4 datagram (no preamble, no FCS), checksums filled in.
std::vector<std::uint8_t> udp_frame(const std::vector<std::uint8_t>& payload, std::uint16_t ip_id);
constexpr std::size_t kUdpFrameOverhead = 14 + 20 + 8;
constexpr std::uint16_t kUdpSrcPort = 40000, kUdpDstPort = 40001;

// pcap (nanosecond time stamps, link type Ethernet).
struct PcapRecord {
    std::uint64_t time_ps;
    std::vector<std::uint8_t> frame;
};
std::string pcap_file(const std::vector<PcapRecord>& records);
// Its parts, for a capture written as it is made: the file header, then each record.
std::string pcap_header();
void append_pcap_record(std::string& out, const PcapRecord& record);
// Reads back what pcap_file wrote; returns false on a malformed file.
bool read_pcap(const std::string& path, std::vector<PcapRecord>& out);
// Extracts the UDP payload of a frame built by udp_frame; returns false otherwise.
bool udp_payload(const std::vector<std::uint8_t>& frame, std::vector<std::uint8_t>& payload);

}  // namespace binofeat
