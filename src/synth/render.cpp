#include <cbostm/synth/render.hpp>

#include "intersect.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace cbostm::synth {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr int kTile = 16;

// A primitive seen from this frame's camera: the camera centre and rotation moved into its frame
// once, and its bounding sphere in the sensor frame for the per-tile cull.
struct Prepared {
  Shape shape;
  Eigen::Vector3d half;
  Eigen::Matrix3d R_PS;
  Eigen::Vector3d o_P;
  Eigen::Vector3d c_S;
  double radius;
};

struct Candidate {
  double near;  // no hit of this primitive can be closer [m along the ray]
  int index;
};

// What the rays hit, per pixel, before the sensor model.
struct Hits {
  std::vector<double> z;     // optical-axis depth [m], NaN = nothing hit
  std::vector<float> cosine;  // cos of the incidence angle
  std::vector<int> prim;     // primitive index, -1 = nothing hit
};

Eigen::Vector3d pixel_ray(const SensorModel& s, double u, double v) {
  return Eigen::Vector3d((u - s.cx()) / s.fx(), (v - s.cy()) / s.fy(), 1.0);
}

Hits cast_all(const Scene& scene, const Eigen::Isometry3d& W_T_S, const SensorModel& s) {
  const int W = s.width;
  const int H = s.height;
  const std::size_t N = static_cast<std::size_t>(W) * H;
  Hits hits{std::vector<double>(N, std::numeric_limits<double>::quiet_NaN()), std::vector<float>(N, 0.0f),
            std::vector<int>(N, -1)};

  const Eigen::Matrix3d R_WS = W_T_S.linear();
  const Eigen::Vector3d o_W = W_T_S.translation();
  std::vector<Prepared> prepared;
  prepared.reserve(scene.size());
  for (const Primitive& p : scene.primitives()) {
    const Eigen::Matrix3d R_PW = p.W_T_P.linear().transpose();
    const auto [c_W, r] = bounding_sphere(p);
    prepared.push_back({p.shape, p.half, R_PW * R_WS, R_PW * (o_W - p.W_T_P.translation()),
                        R_WS.transpose() * (c_W - o_W), r});
  }

  // Anything further than this is out of range even after noise.
  const double z_limit = s.max_range * 1.25;
  std::vector<Candidate> list;
  list.reserve(prepared.size());
  for (int v0 = 0; v0 < H; v0 += kTile) {
    const int v1 = std::min(H, v0 + kTile);
    for (int u0 = 0; u0 < W; u0 += kTile) {
      const int u1 = std::min(W, u0 + kTile);
      // The tile's rays lie in a cone around its centre ray; keep the primitives that meet it.
      const Eigen::Vector3d axis = pixel_ray(s, (u0 + u1 - 1) / 2.0, (v0 + v1 - 1) / 2.0).normalized();
      double cos_beta = 1.0;
      for (double cu : {u0 - 0.5, u1 - 0.5})
        for (double cv : {v0 - 0.5, v1 - 0.5}) cos_beta = std::min(cos_beta, axis.dot(pixel_ray(s, cu, cv).normalized()));
      const double beta = std::acos(std::clamp(cos_beta, -1.0, 1.0));
      list.clear();
      for (std::size_t i = 0; i < prepared.size(); ++i) {
        const Prepared& p = prepared[i];
        const double dist = p.c_S.norm();
        if (dist <= p.radius) {
          list.push_back({0.0, static_cast<int>(i)});
          continue;
        }
        const double angle = std::acos(std::clamp(p.c_S.dot(axis) / dist, -1.0, 1.0));
        if (angle > beta + std::asin(p.radius / dist)) continue;
        list.push_back({dist - p.radius, static_cast<int>(i)});
      }
      std::sort(list.begin(), list.end(), [](const Candidate& a, const Candidate& b) { return a.near < b.near; });

      for (int v = v0; v < v1; ++v) {
        for (int u = u0; u < u1; ++u) {
          const Eigen::Vector3d ray = pixel_ray(s, u, v);
          const double len = ray.norm();
          const Eigen::Vector3d unit = ray / len;
          double best = z_limit * len;
          int best_index = -1;
          double best_cos = 0.0;
          for (const Candidate& c : list) {
            if (c.near >= best) break;
            const Prepared& p = prepared[static_cast<std::size_t>(c.index)];
            const Eigen::Vector3d d = p.R_PS * unit;
            double t = 0.0;
            Eigen::Vector3d n;
            if (detail::intersect_local(p.shape, p.half, p.o_P, d, best, t, n)) {
              best = t;
              best_index = c.index;
              best_cos = std::abs(n.dot(d));
            }
          }
          if (best_index < 0) continue;
          const std::size_t i = static_cast<std::size_t>(v) * W + u;
          hits.z[i] = best / len;
          hits.cosine[i] = static_cast<float>(best_cos);
          hits.prim[i] = best_index;
        }
      }
    }
  }
  return hits;
}

// Pixels the projector cannot light: along a row, the pattern coordinate u_p = u - fx * b_p / z must
// keep its order; a pixel whose pattern coordinate lies behind one already seen on the projector's
// side is in the shadow of something nearer.
void projector_shadows(const Hits& hits, const std::vector<char>& glass, const SensorModel& s, std::vector<char>& lost) {
  if (s.projector_offset == 0.0) return;
  const double fb = s.fx() * s.projector_offset;
  const int W = s.width;
  for (int v = 0; v < s.height; ++v) {
    const std::size_t row = static_cast<std::size_t>(v) * W;
    double extreme = s.projector_offset > 0.0 ? std::numeric_limits<double>::infinity()
                                              : -std::numeric_limits<double>::infinity();
    for (int k = 0; k < W; ++k) {
      const int u = s.projector_offset > 0.0 ? W - 1 - k : k;  // scan from the projector's side
      const std::size_t i = row + u;
      if (std::isnan(hits.z[i]) || glass[i]) continue;
      const double up = u - fb / hits.z[i];
      if (s.projector_offset > 0.0) {
        if (up > extreme) lost[i] = 1;
        extreme = std::min(extreme, up);
      } else {
        if (up < extreme) lost[i] = 1;
        extreme = std::max(extreme, up);
      }
    }
  }
}

// Length of the run of equal surface ids through each pixel, along rows and columns; the shorter.
std::vector<int> surface_runs(const std::vector<int>& surface, int W, int H) {
  std::vector<int> run(surface.size(), 0);
  for (int v = 0; v < H; ++v) {
    int start = 0;
    for (int u = 1; u <= W; ++u) {
      const std::size_t row = static_cast<std::size_t>(v) * W;
      if (u == W || surface[row + u] != surface[row + start]) {
        for (int k = start; k < u; ++k) run[row + k] = u - start;
        start = u;
      }
    }
  }
  for (int u = 0; u < W; ++u) {
    int start = 0;
    for (int v = 1; v <= H; ++v) {
      if (v == H || surface[static_cast<std::size_t>(v) * W + u] != surface[static_cast<std::size_t>(start) * W + u]) {
        for (int k = start; k < v; ++k) {
          auto& r = run[static_cast<std::size_t>(k) * W + u];
          r = std::min(r, v - start);
        }
        start = v;
      }
    }
  }
  return run;
}

}  // namespace

std::vector<float> render_exact_depth(const Scene& scene, const Eigen::Isometry3d& W_T_S_true, const SensorModel& sensor) {
  sensor.validate();
  const Hits hits = cast_all(scene, W_T_S_true, sensor);
  std::vector<float> depth(hits.z.size(), kNaN);
  for (std::size_t i = 0; i < depth.size(); ++i) {
    if (hits.prim[i] < 0 || scene.primitives()[static_cast<std::size_t>(hits.prim[i])].material.glass) continue;
    if (hits.z[i] < sensor.min_range || hits.z[i] > sensor.max_range) continue;
    depth[i] = static_cast<float>(hits.z[i]);
  }
  return depth;
}

Frame render(const Scene& scene, const Eigen::Isometry3d& W_T_S_true, const SensorModel& s, std::mt19937_64& rng) {
  s.validate();
  const int W = s.width;
  const int H = s.height;
  const std::size_t N = static_cast<std::size_t>(W) * H;
  const Hits hits = cast_all(scene, W_T_S_true, s);
  const auto& prims = scene.primitives();

  std::vector<char> glass(N, 0);
  std::vector<int> surface(N, -1);
  for (std::size_t i = 0; i < N; ++i) {
    if (hits.prim[i] < 0) continue;
    const Primitive& p = prims[static_cast<std::size_t>(hits.prim[i])];
    glass[i] = p.material.glass ? 1 : 0;
    surface[i] = p.surface;
  }
  // Geometry-valid depth: a surface was hit that can return the pattern.
  auto valid = [&](std::size_t i) { return hits.prim[i] >= 0 && !glass[i]; };

  std::vector<char> lost(N, 0);
  projector_shadows(hits, glass, s, lost);
  const std::vector<int> runs = surface_runs(surface, W, H);

  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double fb = s.fx() * s.baseline;
  // sigma_z = noise_k z^2 is the total error; quantisation to 1/subpixel px already contributes
  // (1/subpixel)/sqrt(12) px of it, the rest is random (in disparity, so constant in pixels).
  const double sigma_total_px = s.noise_scale * s.noise_k * fb;
  const double sigma_quant_px = s.subpixel > 0.0 ? (1.0 / s.subpixel) / std::sqrt(12.0) : 0.0;
  const double sigma_random_px =
      std::sqrt(std::max(0.0, sigma_total_px * sigma_total_px - sigma_quant_px * sigma_quant_px));
  const double cos_max_incidence = std::cos(s.max_incidence_deg * std::numbers::pi / 180.0);

  Frame frame;
  frame.width = static_cast<std::uint32_t>(W);
  frame.height = static_cast<std::uint32_t>(H);
  frame.W_T_S = W_T_S_true;
  frame.points.assign(N, Eigen::Vector3f::Constant(kNaN));

  const int du[4] = {1, -1, 0, 0};
  const int dv[4] = {0, 0, 1, -1};
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * W + u;
      // The same number of draws for every pixel keeps the noise of one pixel independent of
      // what its neighbours hit.
      const double r_signal = uniform(rng);
      const double r_thin = uniform(rng);
      const double r_edge = uniform(rng);
      const double r_mix = uniform(rng);
      const double r_missing = uniform(rng);
      const double r_noise = gauss(rng);
      if (!valid(i) || lost[i]) continue;
      double z = hits.z[i];
      const Material& m = prims[static_cast<std::size_t>(hits.prim[i])].material;

      // Weak or grazing returns.
      const double cosine = hits.cosine[i];
      if (cosine < cos_max_incidence) continue;
      const double signal = m.albedo * cosine / (z * z);
      if (signal < s.signal_hi) {
        const double p_return = s.signal_hi > s.signal_lo ? (signal - s.signal_lo) / (s.signal_hi - s.signal_lo) : 1.0;
        if (r_signal >= p_return) continue;
      }
      // Thin structures.
      if (s.thin_px > 0.0 && runs[i] < s.thin_px && r_thin < 1.0 - runs[i] / s.thin_px) continue;
      // Depth discontinuities: find the neighbour across the largest jump.
      double jump_z = 0.0;
      bool edge = false;
      for (int k = 0; k < 4; ++k) {
        const int nu = u + du[k];
        const int nv = v + dv[k];
        if (nu < 0 || nv < 0 || nu >= W || nv >= H) continue;
        const std::size_t j = static_cast<std::size_t>(nv) * W + nu;
        if (!valid(j)) {
          edge = true;
          continue;
        }
        const double zj = hits.z[j];
        if (std::abs(zj - z) > s.edge_jump * std::min(z, zj)) {
          edge = true;
          if (std::abs(zj - z) > std::abs(jump_z - z) || jump_z == 0.0) jump_z = zj;
        }
      }
      if (edge) {
        if (r_edge < s.edge_dropout) continue;
        if (jump_z > 0.0 && r_edge < s.edge_dropout + s.edge_flying) z += r_mix * (jump_z - z);
      }
      if (r_missing < s.missing) continue;
      // Triangulation: noisy, quantised disparity.
      double d = fb / z + sigma_random_px * r_noise;
      if (s.subpixel > 0.0) d = std::round(d * s.subpixel) / s.subpixel;
      if (d <= 0.0) continue;
      z = fb / d;
      if (s.depth_unit > 0.0) z = std::round(z / s.depth_unit) * s.depth_unit;
      if (z < s.min_range || z > s.max_range) continue;
      frame.points[i] = Eigen::Vector3f(static_cast<float>((u - s.cx()) * z / s.fx()),
                                        static_cast<float>((v - s.cy()) * z / s.fy()), static_cast<float>(z));
    }
  }
  return frame;
}

}  // namespace cbostm::synth
