#include "soc.hpp"

#include <algorithm>

#include "calibration.hpp"
#include "params.hpp"

namespace binofeat::model {

Soc::Soc(sc_core::sc_module_name name, const SocConfig& cfg, FrameSource& source, int frames,
         Tracer& tracer)
    : sc_module(name),
      stats(sc_core::sc_time(1e6 / cfg.pl_clock_mhz, sc_core::SC_PS)),
      cfg_(cfg),
      pl_(cfg.pl_clock_mhz),
      irq_("irq") {
    if (source.width() != cfg.width || source.height() != cfg.height) {
        throw InputError("input is " + std::to_string(source.width()) + "x" +
                         std::to_string(source.height()) + " but soc.width x soc.height is " +
                         std::to_string(cfg.width) + "x" + std::to_string(cfg.height) + " (" +
                         source.describe() + "; set soc.width and soc.height to match)");
    }
    if (source.cameras() < cfg.cameras()) {
        throw InputError("binocular mode needs a right camera input (" + source.describe() + ")");
    }
    if (cfg.rect.calib.empty()) {
        maps_[0] = maps_[1] = RectifyMap::identity(cfg.width, cfg.height, cfg.rect.frac_bits);
    } else {
        StereoMaps m = load_stereo_maps(cfg.rect.calib, cfg.width, cfg.height, cfg.rect.frac_bits);
        maps_[0] = std::move(m.left);
        maps_[1] = std::move(m.right);
    }
    address_map_.frame_bytes = static_cast<std::uint64_t>(cfg.width) * cfg.height;
    const int cams = cfg.cameras();
    ddr = std::make_unique<Ddr>("ddr", pl_, cfg.ddr, address_map_, stats, tracer);
    frame_buffers = std::make_unique<FrameBuffers>("frame_buffers", cams, stats, tracer);
    for (int c = 0; c < cams; ++c) {
        const std::string side = c ? "R" : "L";
        camera[c] = std::make_unique<Camera>(("camera_" + side).c_str(), c, cfg_, source, tracer);
        capture[c] = std::make_unique<Capture>(("capture_" + side).c_str(), c, cfg_, pl_,
                                               address_map_, *frame_buffers, stats, tracer);
        camera[c]->cam2cap.bind(capture[c]->cam2cap);
        capture[c]->cap2ddr.bind(ddr->axi);
        // One sensor-enable line for both cameras: they start on the same pixel-clock edge,
        // once every capture block has been enabled.
        capture[c]->on_enable = [this, cams] {
            if (++captures_enabled_ < cams) return;
            for (int k = 0; k < cams; ++k) camera[k]->enable();
        };
    }
    const RectifyMap* maps[2] = {&maps_[0], &maps_[1]};
    rect = std::make_unique<Rectifier>("rect", cfg_, pl_, address_map_, *frame_buffers, maps, stats,
                                       tracer);
    mb = std::make_unique<MultiBuffer>("mb", cfg_, stats, tracer, features);
    fe = std::make_unique<FeatureExtractor>("fe", cfg_, pl_, *mb, stats, tracer);
    tx_fifo = std::make_unique<TxFifo>("tx_fifo", cfg.me.tx_fifo_depth, stats, tracer);
    me = std::make_unique<MatchExecutor>("me", cfg_, pl_, *mb, *tx_fifo, stats, tracer);
    dma = std::make_unique<Dma>("dma", cfg_, pl_, *tx_fifo, stats, tracer);
    arm = std::make_unique<Arm>("arm", cfg_, pl_, stats, tracer);
    eth = std::make_unique<EthernetMac>("eth", cfg_, frames, stats, tracer);
    rect->rect2ddr.bind(ddr->axi);
    rect->rect2fe.bind(fe->rect2fe);
    fe->fe2mb.bind(mb->fe2mb);
    me->mb2me.bind(mb->mb2me);
    dma->dma2ddr.bind(ddr->axi);
    arm->arm2ddr.bind(ddr->axi);
    arm->arm2dma.bind(dma->regs);
    arm->arm2me.bind(me->regs);
    arm->arm2cap_l.bind(capture[0]->regs);
    if (cams > 1) {
        arm->arm2cap_r.bind(capture[1]->regs);
    } else {
        no_regs_ = std::make_unique<tlm_utils::simple_target_socket<Soc>>("no_regs");
        no_regs_->register_b_transport(this, &Soc::no_regs);
        arm->arm2cap_r.bind(*no_regs_);
    }
    arm->arm2eth.bind(eth->arm2eth);
    dma->irq.bind(irq_);
    arm->irq.bind(irq_);
}

std::vector<Match> Soc::received_matches() const {
    std::vector<Match> out;
    std::vector<std::uint8_t> payload;
    for (const auto& r : eth->sent()) {
        PayloadView v;
        if (!udp_payload(r.frame, payload) || !parse_payload(payload.data(), payload.size(), v))
            continue;
        for (std::uint64_t w : v.words) out.push_back(unpack_result(w, v.frame));
    }
    std::stable_sort(out.begin(), out.end(), [](const Match& a, const Match& b) {
        if (a.frame != b.frame) return a.frame < b.frame;
        if (a.kind != b.kind) return a.kind == MatchKind::Stereo;
        if (a.y0 != b.y0) return a.y0 < b.y0;
        return a.x0 < b.x0;
    });
    return out;
}

}  // namespace binofeat::model
