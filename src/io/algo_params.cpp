#include "io/algo_params.hpp"

namespace binofeat {

void register_params(ParamTable& t, AlgoParams& p, std::string& datapath_text) {
    datapath_text = p.extractor.datapath == Datapath::Fixed ? "fixed" : "float";
    t.add("algo.datapath", &datapath_text, {"fixed", "float"},
          "feature extractor arithmetic: bit-accurate fixed point or the floating-point twin");
    t.add("algo.threshold", &p.extractor.threshold, 0, 1e9, "det(H)",
          "detection threshold on det(H) of area-normalised responses, intensities 0..255");
    t.add("algo.omega", &p.extractor.omega, 0, 2, "", "Eq. 3 weight of Dxy");
    t.add("algo.integral_bits", &p.extractor.fx.integral_bits, 21, 32, "bits",
          "integral image word; wraps modulo 2^bits (box sums of side 51 need 21)");
    t.add("algo.inv_area_shift", &p.extractor.fx.inv_area_shift, 8, 30, "bits",
          "1/L^2 is stored as round(2^shift / L^2)");
    t.add("algo.response_frac_bits", &p.extractor.fx.response_frac_bits, 0, 12, "bits",
          "fraction bits of the normalised Dxx, Dyy, Dxy; det(H) has twice as many");
    t.add("algo.omega_frac_bits", &p.extractor.fx.omega_frac_bits, 1, 16, "bits",
          "omega is stored as round(omega * 2^bits)");
    t.add("algo.hamming_threshold", &p.match.hamming_threshold, 0, 128, "bits",
          "a match passes when its Hamming distance <= this");
    // A coordinate's range, the widest record's: binofeat-sim checks them against its own
    // soc.coordinate_bits.
    const int max_coordinate = (1 << kMaxCoordinateBits) - 1;
    t.add("algo.parallel_tolerance", &p.match.parallel_tolerance, 0, max_coordinate, "px",
          "stereo parallel check: |yL - yR| <= this (binofeat-sim: below "
          "2^soc.coordinate_bits)");
    t.add("algo.max_disparity", &p.match.max_disparity, 0, max_coordinate, "px",
          "stereo parallel check: 0 <= xL - xR <= this (binofeat-sim: below "
          "2^soc.coordinate_bits)");
    t.add("algo.ratio_percent", &p.match.ratio_percent, 0, 100, "%",
          "ratio test: a match passes only when its distance x 100 < this x the second-best "
          "distance (0: off, the paper's first minimum alone)");
    t.add("algo.left_right", &p.match.left_right,
          "stereo left-right consistency check: a match passes only when the right point's own "
          "best left point is the query (the match executor runs a reverse pass first)");
    t.add("algo.max_records", &p.max_records, 1, 1 << 20, "records",
          "key-point records a multi-buffer section holds per image; later ones are dropped");
}

void validate(const AlgoParams& p, int width, int height) {
    const int min_side = 2 * kBorder + 1;
    if (width < min_side || height < min_side) {
        throw ParamError("image " + std::to_string(width) + "x" + std::to_string(height) +
                         " is smaller than the " + std::to_string(min_side) + "x" +
                         std::to_string(min_side) + " the windows need");
    }
    // The widest record a design may choose (soc.coordinate_bits); binofeat-sim checks the
    // image against its own width first.
    const int max_side = 1 << kMaxCoordinateBits;
    if (width > max_side || height > max_side) {
        throw ParamError("image " + std::to_string(width) + "x" + std::to_string(height) +
                         " does not fit the " + std::to_string(kMaxCoordinateBits) +
                         "-bit coordinates of the widest record (at most " +
                         std::to_string(max_side) + "x" + std::to_string(max_side) + ")");
    }
    if (p.extractor.fx.inv_area_shift < p.extractor.fx.response_frac_bits) {
        throw ParamError("algo.inv_area_shift must be >= algo.response_frac_bits");
    }
}

}  // namespace binofeat
