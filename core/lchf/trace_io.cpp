#include "lchf/trace_io.h"

#include <cstdio>
#include <nlohmann/json.hpp>

#include "dataset/images.h"
#include "dataset/json_fields.h"
#include "render/heat_map.h"

namespace lchf::detector {
namespace {

// The picture the studio's inspector shows at its default opacity: the map over the image.
cv::Mat heat(const cv::Mat& values, double max_value, const cv::Mat& colour) {
  const cv::Mat coloured = colouriseHeat(values, max_value);
  return colour.empty() ? coloured : blendOver(colour, coloured, 0.7);
}

nlohmann::json hypothesisJson(const Hypothesis& h) {
  return {{"obj_id", h.obj_id},
          {"score", h.score},
          {"vote_score", h.vote_score},
          {"verification", h.depth_agreement},
          {"valid", h.valid},
          {"first_iteration", h.first_iteration},
          {"cam_R_m2c", json_fields::matrixToJsonRowMajor(h.cam_from_model.rotation)},
          {"cam_t_m2c", json_fields::vectorToJson(h.cam_from_model.translation)}};
}

}  // namespace

void writeTrace(const std::filesystem::path& dir, const DetectionResult& result, const cv::Mat& colour_bgr) {
  nlohmann::json root = {{"patches", result.patches}, {"seconds", result.seconds}};
  nlohmann::json iterations = nlohmann::json::array();
  for (const IterationTrace& it : result.trace) {
    char name[32];
    std::snprintf(name, sizeof name, "iter_%02d", it.iteration);
    const double vmax = mapMaximum(it.vote_map);
    writeColourImage(dir / (std::string(name) + "_votes.png"), heat(it.vote_map, vmax, colour_bgr));
    writeColourImage(dir / (std::string(name) + "_foreground.png"), heat(it.foreground_probability, 1.0, colour_bgr));
    nlohmann::json hyps = nlohmann::json::array();
    for (size_t h = 0; h < it.hypotheses.size(); ++h) {
      hyps.push_back(hypothesisJson(it.hypotheses[h]));
      if (!it.hypotheses[h].consensus_mask.empty()) {
        writeMaskImage(dir / (std::string(name) + "_consensus_" + std::to_string(h) + ".png"), it.hypotheses[h].consensus_mask);
      }
    }
    iterations.push_back({{"iteration", it.iteration}, {"trees", it.trees}, {"vote_max", vmax}, {"hypotheses", hyps}});
  }
  root["iterations"] = iterations;
  nlohmann::json finals = nlohmann::json::array();
  for (const Hypothesis& h : result.hypotheses) finals.push_back(hypothesisJson(h));
  root["final"] = finals;
  json_fields::writeJsonAtomically(dir / "trace.json", root);
}

}  // namespace lchf::detector
