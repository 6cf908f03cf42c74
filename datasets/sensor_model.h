// Sensor realism: a structured-light (Kinect v1 / Xtion) depth model and a
// colour camera model.
//
// Depth follows Khoshelham & Elberink, "Accuracy and Resolution of Kinect
// Depth Data for Indoor Mapping Applications", Sensors 12(2):1437–1454, 2012:
// the sensor measures disparity d = f·b / z between the projected IR pattern
// and its reference (f ≈ 580 px, baseline b ≈ 7.5 cm), with 1/8-pixel
// sub-pixel resolution, so
//   - quantisation: depth steps of Δz = z² / (8 f b)   (≈ 2.9 mm at 1 m, 4.6 cm at 4 m)
//   - random error: σ_z = z² σ_d / (f b)            (σ_d = 0.07 px: 4 cm at 5 m, their Fig. 9)
// The measured depth is z' = f b / q(f b / z + σ_d n), n ~ N(0, 1), q rounding
// to 1/8 px, whose standard deviation is ≈ sqrt(σ_z² + Δz²/12)
// (DepthNoiseStdModel; tests/datasets/sensor_model_test.cc measures it at
// 1–4 m). On top of that:
//   - projector shadows: a point the projector (b to the side of the camera)
//     cannot see gets no depth; tested with a second depth buffer rendered
//     from the projector;
//   - dropouts on dark (low IR reflectance) and specular materials, in blobs,
//     and at grazing incidence; no depth outside [min_range, max_range];
//   - flying pixels: mixed depths between foreground and background at
//     depth discontinuities.
// Depth is rendered from the colour camera, i.e. registered to colour (as
// OpenNI's hardware registration gives); recording.yaml says so.
//
// Colour: the rasteriser's Lambertian shading, vignetting, photon shot noise
// plus read noise, and the JPEG artefacts of the written file.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>

#include "datasets/random.h"
#include "datasets/renderer.h"
#include "io/options.h"

namespace orpose::synth {

struct SensorOptions {
  double focal_px = 580;        // f of the disparity model (IR camera), px
  double baseline_m = 0.075;    // projector–camera baseline b
  int subpixel = 8;             // disparity steps per pixel
  double sigma_disparity_px = 0.07;
  double min_range_m = 0.5;
  double max_range_m = 4.5;
  bool projector_shadows = true;
  double dark_ir_threshold = 0.2;    // IR reflectance below this drops out...
  double dark_dropout = 0.85;        // ...with this probability at reflectance 0
  double specular_dropout = 0.5;     // probability on specular materials
  double grazing_cos = 0.12;         // |cos incidence| below this: no depth
  double flying_pixel_prob = 0.5;    // at a depth discontinuity > 10 cm
  double colour_read_noise = 2.0;    // colour noise σ in 8-bit levels...
  double colour_shot_noise = 0.6;    // ...plus this times sqrt(level)
  double vignetting = 0.25;          // brightness loss at the image corners
  int jpeg_quality = 90;             // colour JPEG quality (the artefacts)

  void Describe(OptionsDescriber& d);
};

// The depth model on one value: z (metres) -> measured z (metres), 0 when the
// disparity falls outside the sensor's range.
double MeasureDepth(double z, const SensorOptions& o, Rng* rng);
// Predicted standard deviation of MeasureDepth at depth z (see the header).
double DepthNoiseStdModel(double z, const SensorOptions& o);
// The quantisation step Δz at depth z.
double DepthStep(double z, const SensorOptions& o);

// Simulated uint16 depth (mm, 0 = invalid) of the view rendered in `render`.
// `projector` is the depth-only render from view.Shifted(+b along x) (or
// empty to skip shadows); `labels` gives materials.
cv::Mat SimulateDepth(const RenderBuffers& render, const RenderBuffers& projector, const PinholeView& view,
                      const std::vector<Label>& labels, const SensorOptions& o, uint64_t seed);

// Simulated 8-bit BGR image of the render (before JPEG).
cv::Mat SimulateColour(const RenderBuffers& render, const SensorOptions& o, uint64_t seed);

// The reference implementation of SimulateDepth: the model written out per
// pixel as above (MeasureDepth per pixel, the blob field hashed per pixel).
// SimulateDepth gives the same bytes faster (a vectorised pass over the
// neighbourhood and incidence, the blob lattice hashed once, per-row and
// per-column tables, a per-disparity-step depth table in place of
// MeasureDepth's divisions, the same noise draws in the same order);
// tests/datasets/synth_test.cc compares them, the benchmark times both.
cv::Mat SimulateDepthReference(const RenderBuffers& render, const RenderBuffers& projector, const PinholeView& view,
                               const std::vector<Label>& labels, const SensorOptions& o, uint64_t seed);

}  // namespace orpose::synth
