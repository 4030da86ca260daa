// libFuzzer target: the result stream's decoders. The input is read as a pcap file (read_pcap),
// and each record, and the input itself, as an Ethernet frame (udp_payload) and as a result
// payload (parse_payload), of either version. What decodes must encode back to the same bytes
// (make_payload, pack_result at the payload's coordinate width, pcap_file); a difference aborts,
// as does a sanitizer report.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "fuzz_scratch.hpp"
#include "io/results.hpp"

namespace {

using namespace binofeat;

void check_payload(const std::vector<std::uint8_t>& bytes) {
    PayloadView view;
    if (!parse_payload(bytes.data(), bytes.size(), view)) return;
    if (view.count != static_cast<int>(view.words.size())) std::abort();
    const int c = view.coordinate_bits;
    if (c < kMinCoordinateBits || c > kMaxCoordinateBits) std::abort();
    if ((bytes[2] == 1) != (c == kPaperCoordinateBits)) std::abort();
    const std::uint64_t reserved = (std::uint64_t{1} << result_reserved_bits(c)) - 1u;
    for (std::uint64_t w : view.words) {
        if (pack_result(unpack_result(w, view.frame, c), c) != (w & ~reserved)) std::abort();
    }
    // Only the flags' defined bits survive a parse: "last", and in version 2 the width.
    std::vector<std::uint8_t> expected = bytes;
    expected[3] &= bytes[2] == 1 ? 0x01 : 0xF1;
    const std::vector<std::uint8_t> again =
        make_payload(view.frame, view.sequence, view.last, view.words.data(), view.words.size(), c);
    if (again != expected) std::abort();
}

void check_frame(const std::vector<std::uint8_t>& frame) {
    std::vector<std::uint8_t> payload;
    if (udp_payload(frame, payload)) check_payload(payload);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::vector<std::uint8_t> bytes(data, data + size);
    check_frame(bytes);
    check_payload(bytes);
    std::vector<PcapRecord> records;
    if (read_pcap(fuzz::scratch_file(data, size, "input.pcap"), records)) {
        for (const PcapRecord& r : records) check_frame(r.frame);
        std::vector<PcapRecord> again;
        const std::vector<std::uint8_t> written = [&] {
            const std::string s = pcap_file(records);
            return std::vector<std::uint8_t>(s.begin(), s.end());
        }();
        if (!read_pcap(fuzz::scratch_file(written.data(), written.size(), "again.pcap"), again))
            std::abort();
        if (again.size() != records.size()) std::abort();
        for (std::size_t i = 0; i < again.size(); ++i)
            if (again[i].frame != records[i].frame) std::abort();
    }
    return 0;
}
