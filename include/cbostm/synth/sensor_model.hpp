#pragma once
// The simulated depth camera: every number of the sensor model in one struct, with the defaults of
// an Orbbec Astra (structured light, 640x480). Units are in the names or the comments.
#include <filesystem>

namespace cbostm::synth {

struct SensorModel {
  // Pinhole geometry. Focal lengths follow from the field of view: fx = (width/2) / tan(fov_h/2).
  int width = 640;
  int height = 480;
  double fov_h_deg = 60.0;
  double fov_v_deg = 49.5;
  double min_range = 0.6;  // [m] depth (optical z) below which the camera reports nothing
  double max_range = 8.0;  // [m]

  // Structured-light triangulation: depth comes from the disparity d = fx * baseline / z between the
  // projected pattern and the IR camera, estimated to 1/subpixel of a pixel. The projector sits at
  // +projector_offset along the optical x axis; surfaces it cannot light return nothing (shadows).
  double baseline = 0.075;        // [m]
  double projector_offset = 0.075; // [m], signed, along x of the optical frame
  double subpixel = 8.0;          // disparity steps per pixel
  // Random depth error sigma_z = noise_k * z^2 (Khoshelham & Elberink 2012 measured ~1.4 mm at 1 m
  // for the Kinect, whose optics the Astra shares); applied in disparity, times noise_scale.
  double noise_k = 1.4e-3;        // [1/m]
  double noise_scale = 1.0;       // 0 = no random error (quantisation stays)
  double depth_unit = 0.001;      // [m] the camera reports integer millimetres

  // Returns need enough signal: s = albedo * cos(incidence) / z^2. Below signal_lo nothing comes
  // back, above signal_hi always; linear between. Surfaces seen more obliquely than
  // max_incidence_deg never return.
  double signal_lo = 0.004;   // [1/m^2]
  double signal_hi = 0.015;   // [1/m^2]
  double max_incidence_deg = 80.0;

  // Depth discontinuities (a jump of more than edge_jump * z between neighbours): the pixels on
  // both sides drop out with edge_dropout, or become flying pixels (a depth between the two
  // surfaces) with edge_flying.
  double edge_jump = 0.025;
  double edge_dropout = 0.35;
  double edge_flying = 0.15;
  // The pattern is matched over a window, so a surface fewer than thin_px pixels across (chair
  // legs, handles) loses each pixel with probability 1 - run/thin_px.
  double thin_px = 9.0;
  // Pixels that return nothing for no geometric reason.
  double missing = 0.003;

  [[nodiscard]] double fx() const;
  [[nodiscard]] double fy() const;
  [[nodiscard]] double cx() const { return (width - 1) / 2.0; }
  [[nodiscard]] double cy() const { return (height - 1) / 2.0; }
  // sigma_z at depth z, including noise_scale [m].
  [[nodiscard]] double sigma(double z) const { return noise_scale * noise_k * z * z; }
  // Throws cbostm::Error naming the field when a value is out of range.
  void validate() const;

  // The same geometry with every imperfection off: exact depth, no dropouts. For tests.
  [[nodiscard]] static SensorModel ideal();
};

// Lays the keys of a YAML file (the field names above, e.g. `noise_k: 1.4e-3`) over `base`.
// Unknown keys and bad values throw cbostm::Error as "FILE:LINE: KEY: what is wrong".
[[nodiscard]] SensorModel load_sensor_model(const std::filesystem::path& path, SensorModel base = {});

}  // namespace cbostm::synth
