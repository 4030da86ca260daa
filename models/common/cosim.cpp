#include "common/cosim.hpp"

#include <algorithm>
#include <cstdio>

namespace binofeat::model {

namespace {

const char* kind_name(CosimEvent::Kind k) {
    switch (k) {
        case CosimEvent::Kind::Start:
            return "start";
        case CosimEvent::Kind::Word:
            return "word";
        case CosimEvent::Kind::End:
            return "end-of-frame word";
    }
    return "?";
}

std::string describe(const CosimEvent& e) {
    char text[96];
    if (e.kind == CosimEvent::Kind::Word) {
        std::snprintf(text, sizeof text, "word 0x%016llx in cycle %llu",
                      static_cast<unsigned long long>(e.value),
                      static_cast<unsigned long long>(e.cycle));
    } else {
        std::snprintf(text, sizeof text, "%s in cycle %llu", kind_name(e.kind),
                      static_cast<unsigned long long>(e.cycle));
    }
    return "frame " + std::to_string(e.frame) + " " + text;
}

}  // namespace

void CosimComparison::rtl(const CosimEvent& e) {
    rtl_.push_back(e);
    pair();
}

void CosimComparison::tlm(const CosimEvent& e) {
    tlm_.push_back(e);
    pair();
}

void CosimComparison::pair() {
    while (!rtl_.empty() && !tlm_.empty()) {
        const CosimEvent a = rtl_.front(), b = tlm_.front();
        rtl_.pop_front();
        tlm_.pop_front();
        ++events_;
        const std::uint64_t difference = a.cycle > b.cycle ? a.cycle - b.cycle : b.cycle - a.cycle;
        if (difference > max_difference_) max_difference_ = difference;
        const bool same_event = a.frame == b.frame && a.kind == b.kind && a.value == b.value;
        if ((difference != 0 || !same_event) && first_difference_.empty()) {
            first_difference_ = "event " + std::to_string(index_in_frame_) + " of frame " +
                                std::to_string(b.frame) + ": RTL " + describe(a) + ", TLM " +
                                describe(b);
        }
        if (b.kind == CosimEvent::Kind::End) {
            ++frames_;
            index_in_frame_ = 0;
        } else {
            ++index_in_frame_;
        }
    }
}

void CosimComparison::finish(std::uint64_t cycle) {
    for (std::deque<CosimEvent>* side : {&rtl_, &tlm_}) {
        while (!side->empty() && side->back().cycle >= cycle) side->pop_back();
    }
}

nlohmann::ordered_json CosimComparison::merged(const std::vector<const CosimComparison*>& parts) {
    nlohmann::ordered_json j = parts.empty() ? CosimComparison().json() : parts[0]->json();
    for (std::size_t i = 1; i < parts.size(); ++i) {
        const nlohmann::ordered_json p = parts[i]->json();
        for (const char* key : {"frames_compared", "events_compared", "unmatched_events"})
            j[key] = j[key].get<std::uint64_t>() + p[key].get<std::uint64_t>();
        j["max_cycle_difference"] = std::max(j["max_cycle_difference"].get<std::uint64_t>(),
                                             p["max_cycle_difference"].get<std::uint64_t>());
    }
    if (parts.size() > 1) {
        j["first_difference"] = nullptr;
        for (std::size_t i = 0; i < parts.size(); ++i) {
            if (!parts[i]->first_difference_.empty()) {
                j["first_difference"] =
                    "lane " + std::to_string(i) + ": " + parts[i]->first_difference_;
                break;
            }
        }
    }
    return j;
}

nlohmann::ordered_json CosimComparison::json() const {
    nlohmann::ordered_json j;
    j["frames_compared"] = frames_;
    j["events_compared"] = events_;
    j["max_cycle_difference"] = max_difference_;
    j["first_difference"] = first_difference_.empty() ? nlohmann::ordered_json()
                                                      : nlohmann::ordered_json(first_difference_);
    j["unmatched_events"] = rtl_.size() + tlm_.size();
    return j;
}

}  // namespace binofeat::model
