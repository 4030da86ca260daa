#include "registers.hpp"

#include <cstring>
#include <stdexcept>

namespace binofeat::model {

RegisterFile::RegisterFile(std::vector<Register> regs) : regs_(std::move(regs)) {
    for (const auto& r : regs_) values_.push_back(r.reset);
}

std::uint32_t RegisterFile::read(const std::string& name) const {
    for (std::size_t i = 0; i < regs_.size(); ++i) {
        if (regs_[i].name == name) return values_[i];
    }
    throw std::logic_error("no register " + name);
}

void RegisterFile::set(const std::string& name, std::uint32_t v) {
    for (std::size_t i = 0; i < regs_.size(); ++i) {
        if (regs_[i].name == name) {
            values_[i] = v;
            return;
        }
    }
    throw std::logic_error("no register " + name);
}

void RegisterFile::access(tlm::tlm_generic_payload& p) {
    if (p.get_byte_enable_ptr() != nullptr) {  // 32-bit registers, written whole
        p.set_response_status(tlm::TLM_BYTE_ENABLE_ERROR_RESPONSE);
        return;
    }
    if (p.get_data_length() != 4 || p.get_streaming_width() != 4) {
        p.set_response_status(tlm::TLM_BURST_ERROR_RESPONSE);
        return;
    }
    for (std::size_t i = 0; i < regs_.size(); ++i) {
        if (regs_[i].offset != p.get_address()) continue;
        std::uint32_t v = 0;
        if (p.is_read()) {
            if (regs_[i].access == Access::WO) break;
            std::memcpy(p.get_data_ptr(), &values_[i], 4);
        } else {
            if (regs_[i].access == Access::RO) break;
            std::memcpy(&v, p.get_data_ptr(), 4);
            values_[i] = v;
            if (on_write_) on_write_(regs_[i].name, v);
        }
        p.set_response_status(tlm::TLM_OK_RESPONSE);
        return;
    }
    p.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
}

}  // namespace binofeat::model
