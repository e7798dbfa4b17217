#pragma once
/// Runs the vision stages up to pairing on a test image (the tests' own sequencing, so a stage test does not
/// depend on app/FrontEnd). Heap-allocate it (std::make_unique): the buffers are several MB.
#include "ccc_painter.hpp"
#include "vision/labelling.hpp"
#include "vision/morphology.hpp"
#include "vision/pairing.hpp"
#include "vision/refinement.hpp"
#include "vision/threshold.hpp"

namespace arreg::test {

struct StageChain {
  vision::Params params = vision::Params::forGeometry(CccGeometry{});
  vision::ThresholdOutput threshold;
  vision::MorphologyOutput morphology;
  vision::LabellingOutput labelling;
  vision::PairingOutput pairing;
  StaticVector<vision::Ccc, limits::kMaxCccs> cccs;
  uint32_t refineRejected = 0;

  /// Runs threshold..pairing; true if all stages returned ok.
  bool pair(const TestImage& img) {
    const auto luma = vision::LumaView::grey(img.cview());
    return vision::run(vision::ThresholdInput{luma, &params}, threshold).isOk() &&
           vision::run(vision::MorphologyInput{&threshold.mask, &params}, morphology).isOk() &&
           vision::run(vision::LabellingInput{&morphology.mask}, labelling).isOk() &&
           vision::run(vision::PairingInput{&labelling, &morphology.mask, &params}, pairing).isOk();
  }
  /// pair() then refinement.
  bool all(const TestImage& img) {
    if (!pair(img)) return false;
    vision::RefinementOutput out{&cccs, 0};
    const bool ok =
        vision::run(vision::RefinementInput{vision::LumaView::grey(img.cview()), &pairing.candidates, &params}, out)
            .isOk();
    refineRejected = out.rejected;
    return ok;
  }
};

}  // namespace arreg::test
