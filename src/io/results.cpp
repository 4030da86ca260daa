#include "io/results.hpp"

#include <fstream>
#include <sstream>

namespace binofeat {

std::uint64_t pack_result(const Match& m, int coordinate_bits) {
    const int c = coordinate_bits;
    auto f = [](int v, int bits) { return static_cast<std::uint64_t>(v) & ((1u << bits) - 1u); };
    return (static_cast<std::uint64_t>(m.kind == MatchKind::Trace) << 63) |
           (f(m.x0, c) << (63 - c)) | (f(m.y0, c) << (63 - 2 * c)) | (f(m.x1, c) << (63 - 3 * c)) |
           (f(m.y1, c) << (63 - 4 * c)) | (f(m.distance, 8) << result_reserved_bits(c));
}

Match unpack_result(std::uint64_t w, int frame, int coordinate_bits) {
    const int c = coordinate_bits;
    const std::uint64_t mask = (std::uint64_t{1} << c) - 1u;
    Match m;
    m.frame = frame;
    m.kind = (w >> 63) ? MatchKind::Trace : MatchKind::Stereo;
    m.x0 = static_cast<int>((w >> (63 - c)) & mask);
    m.y0 = static_cast<int>((w >> (63 - 2 * c)) & mask);
    m.x1 = static_cast<int>((w >> (63 - 3 * c)) & mask);
    m.y1 = static_cast<int>((w >> (63 - 4 * c)) & mask);
    m.distance = static_cast<int>((w >> result_reserved_bits(c)) & 0xFF);
    return m;
}

namespace {
// The payload's versions: 1 for the paper's coordinate width, 2 (width in the flags) otherwise.
constexpr std::uint8_t kPaperVersion = 1, kWideVersion = 2;

void put16(std::vector<std::uint8_t>& b, std::uint32_t v) {
    b.push_back(static_cast<std::uint8_t>(v >> 8));
    b.push_back(static_cast<std::uint8_t>(v));
}
void put32le(std::string& s, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) s += static_cast<char>((v >> (8 * i)) & 0xFF);
}
std::uint32_t get16(const std::uint8_t* p) {
    return (std::uint32_t{p[0]} << 8) | p[1];
}
std::uint32_t get32le(const unsigned char* p) {
    return p[0] | (std::uint32_t{p[1]} << 8) | (std::uint32_t{p[2]} << 16) |
           (std::uint32_t{p[3]} << 24);
}
}  // namespace

std::vector<std::uint8_t> make_payload(int frame, int sequence, bool last,
                                       const std::uint64_t* words, std::size_t count,
                                       int coordinate_bits) {
    const bool paper = coordinate_bits == kPaperCoordinateBits;
    const std::uint8_t flags =
        static_cast<std::uint8_t>((paper ? 0 : coordinate_bits << 4) | (last ? 1 : 0));
    std::vector<std::uint8_t> b = {'B', 'F', paper ? kPaperVersion : kWideVersion, flags};
    put16(b, static_cast<std::uint32_t>(frame));
    put16(b, static_cast<std::uint32_t>(sequence));
    put16(b, static_cast<std::uint32_t>(count));
    for (std::size_t i = 0; i < count; ++i) {
        for (int k = 7; k >= 0; --k) b.push_back(static_cast<std::uint8_t>(words[i] >> (8 * k)));
    }
    return b;
}

bool parse_payload(const std::uint8_t* d, std::size_t size, PayloadView& out) {
    if (size < kPayloadHeader || d[0] != 'B' || d[1] != 'F') return false;
    if (d[2] == kPaperVersion) {
        out.coordinate_bits = kPaperCoordinateBits;
    } else if (d[2] == kWideVersion) {
        out.coordinate_bits = d[3] >> 4;
        if (out.coordinate_bits < kMinCoordinateBits || out.coordinate_bits > kMaxCoordinateBits ||
            out.coordinate_bits == kPaperCoordinateBits)
            return false;
    } else {
        return false;
    }
    out.last = d[3] & 1;
    out.frame = static_cast<int>(get16(d + 4));
    out.sequence = static_cast<int>(get16(d + 6));
    out.count = static_cast<int>(get16(d + 8));
    if (size != kPayloadHeader + 8u * out.count) return false;
    out.words.assign(static_cast<std::size_t>(out.count), 0);
    for (int i = 0; i < out.count; ++i) {
        std::uint64_t w = 0;
        for (int k = 0; k < 8; ++k) w = (w << 8) | d[kPayloadHeader + 8 * i + k];
        out.words[static_cast<std::size_t>(i)] = w;
    }
    return true;
}

std::vector<std::uint8_t> udp_frame(const std::vector<std::uint8_t>& payload, std::uint16_t ip_id) {
    std::vector<std::uint8_t> f;
    const std::uint8_t dst_mac[6] = {0x02, 0x00, 0x00, 0x00, 0x00, 0x02};  // the PC
    const std::uint8_t src_mac[6] = {0x02, 0x00, 0x00, 0x00, 0x00, 0x01};  // the SoC
    f.insert(f.end(), dst_mac, dst_mac + 6);
    f.insert(f.end(), src_mac, src_mac + 6);
    put16(f, 0x0800);
    const std::size_t ip = f.size();
    const std::uint32_t udp_len = 8 + static_cast<std::uint32_t>(payload.size());
    f.push_back(0x45);
    f.push_back(0);
    put16(f, 20 + udp_len);
    put16(f, ip_id);
    put16(f, 0x4000);  // don't fragment
    f.push_back(64);
    f.push_back(17);  // UDP
    put16(f, 0);      // checksum, below
    const std::uint8_t src_ip[4] = {10, 0, 0, 1}, dst_ip[4] = {10, 0, 0, 2};
    f.insert(f.end(), src_ip, src_ip + 4);
    f.insert(f.end(), dst_ip, dst_ip + 4);
    std::uint32_t sum = 0;
    for (std::size_t i = 0; i < 20; i += 2) sum += get16(&f[ip + i]);
    while (sum >> 16) sum = (sum & 0xFFFF) + (sum >> 16);
    f[ip + 10] = static_cast<std::uint8_t>(~sum >> 8);
    f[ip + 11] = static_cast<std::uint8_t>(~sum);
    put16(f, kUdpSrcPort);
    put16(f, kUdpDstPort);
    put16(f, udp_len);
    put16(f, 0);  // UDP checksum optional over IPv4
    f.insert(f.end(), payload.begin(), payload.end());
    return f;
}

bool udp_payload(const std::vector<std::uint8_t>& f, std::vector<std::uint8_t>& payload) {
    if (f.size() < kUdpFrameOverhead || get16(&f[12]) != 0x0800 || f[14 + 9] != 17) return false;
    payload.assign(f.begin() + kUdpFrameOverhead, f.end());
    return true;
}

std::string pcap_header() {
    std::string s;
    put32le(s, 0xa1b23c4d);  // nanosecond resolution
    s += std::string("\x02\x00\x04\x00", 4);
    put32le(s, 0);
    put32le(s, 0);
    put32le(s, 65535);
    put32le(s, 1);  // LINKTYPE_ETHERNET
    return s;
}

void append_pcap_record(std::string& s, const PcapRecord& r) {
    const std::uint64_t ns = r.time_ps / 1000;
    put32le(s, static_cast<std::uint32_t>(ns / 1000000000u));
    put32le(s, static_cast<std::uint32_t>(ns % 1000000000u));
    put32le(s, static_cast<std::uint32_t>(r.frame.size()));
    put32le(s, static_cast<std::uint32_t>(r.frame.size()));
    s.append(reinterpret_cast<const char*>(r.frame.data()), r.frame.size());
}

std::string pcap_file(const std::vector<PcapRecord>& records) {
    std::string s = pcap_header();
    for (const auto& r : records) append_pcap_record(s, r);
    return s;
}

bool read_pcap(const std::string& path, std::vector<PcapRecord>& out) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string s = ss.str();
    const auto* p = reinterpret_cast<const unsigned char*>(s.data());
    if (s.size() < 24 || get32le(p) != 0xa1b23c4d) return false;
    std::size_t pos = 24;
    while (pos + 16 <= s.size()) {
        const std::uint64_t sec = get32le(p + pos), ns = get32le(p + pos + 4);
        const std::uint32_t len = get32le(p + pos + 8);
        pos += 16;
        if (pos + len > s.size()) return false;
        out.push_back(
            {(sec * 1000000000u + ns) * 1000u, std::vector<std::uint8_t>(p + pos, p + pos + len)});
        pos += len;
    }
    return pos == s.size();
}

}  // namespace binofeat
