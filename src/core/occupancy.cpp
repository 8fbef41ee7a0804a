#include <cbostm/core/occupancy.hpp>

#include <cbostm/core/error.hpp>

#include <fmt/core.h>

#include <algorithm>
#include <climits>
#include <cmath>

#if defined(__x86_64__) && defined(__GNUC__)
#define CBOSTM_OCCUPANCY_AVX2 1
#include <immintrin.h>
#endif

// Both loops must round alike: no contraction of a*b+c into one FMA, even when the library is
// built with an -march that has FMA (the default x86-64-v2 has none).
#if defined(__clang__)
#pragma STDC FP_CONTRACT OFF
#elif defined(__GNUC__)
#pragma GCC optimize("fp-contract=off")
#endif

namespace cbostm {
namespace {

// Everything the inner loop needs, in float: A_T_S moves a sensor point into the box frame with
// its origin at the box's minimum corner, scaled to cell units.
struct CellMapping {
  Eigen::Matrix3f R;
  Eigen::Vector3f t;
  float lo = 0.0F;  // cells span [lo, n) along each axis
  float nx, ny, nz;

  CellMapping(const Eigen::Isometry3d& W_T_S, const AreaBox& area, const GridShape& grid) {
    const Eigen::Isometry3d A_T_S = area.W_T_A().inverse() * W_T_S;
    const Eigen::Vector3d cells(grid.nx, grid.ny, grid.nz);
    const Eigen::Vector3d scale = cells.cwiseQuotient(area.size);
    R = (scale.asDiagonal() * A_T_S.linear()).cast<float>();
    t = (scale.asDiagonal() * (A_T_S.translation() + area.size / 2.0)).cast<float>();
    nx = static_cast<float>(grid.nx);
    ny = static_cast<float>(grid.ny);
    nz = static_cast<float>(grid.nz);
  }
  // NaN fails every comparison, so non-finite points drop out without a separate test.
  [[nodiscard]] bool inside(const Eigen::Vector3f& u) const {
    return u.x() >= lo && u.x() < nx && u.y() >= lo && u.y() < ny && u.z() >= lo && u.z() < nz;
  }
};

// The half-cell mapping: the coarse one times two, so a point's half-cell coordinate is exactly
// twice its cell coordinate (doubling every product and sum is exact in binary floating point)
// and the zero shift puts every point in the very cell the coarse count does. The grown area
// spans [-1, 2n + 1) in half cells.
CellMapping doubled(CellMapping m) {
  m.R *= 2.0F;
  m.t *= 2.0F;
  m.lo = -1.0F;
  m.nx = 2.0F * m.nx + 1.0F;
  m.ny = 2.0F * m.ny + 1.0F;
  m.nz = 2.0F * m.nz + 1.0F;
  return m;
}

GridShape half_cell_grid(const GridShape& grid) { return {2 * grid.nx + 2, 2 * grid.ny + 2, 2 * grid.nz + 2}; }

// The reference loop, one point at a time. Eigen evaluates each row of R * p + t as
// (R(i,0)*x + (R(i,1)*y + R(i,2)*z)) + t(i) in float without FMA under -march=x86-64-v2; the
// AVX2 loop below does the same operations in the same order, which is what makes it bit-exact.
// kGrown: the doubled mapping, whose cells start at -1; the cell is floor(u) + 1 there.
template <bool kGrown>
void count_scalar(const FrameView& view, const std::byte* first, std::size_t n, const CellMapping& map,
                  const GridShape& grid, AreaOccupancy& out) {
  const auto nx = static_cast<std::size_t>(grid.nx);
  const auto nxy = nx * static_cast<std::size_t>(grid.ny);
  const auto cell = [](float v) {
    if constexpr (kGrown) return static_cast<std::size_t>(std::floor(v) + 1.0F);
    else return static_cast<std::size_t>(v);
  };
  const std::size_t step = view.layout().point_step;
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector3f u = map.R * view.at(first + k * step) + map.t;
    if (!map.inside(u)) continue;
    ++out.counts[cell(u.x()) + nx * cell(u.y()) + nxy * cell(u.z())];
    ++out.points_in_area;
  }
}

#ifdef CBOSTM_OCCUPANCY_AVX2

// The mapping as plain floats, so no Eigen type crosses into the AVX2-compiled function.
struct RowMapping {
  float r[3][3];  // r[i][k] = R(i, k)
  float t[3];
  float lo;
  float n[3];
  int nx, nxy;

  explicit RowMapping(const CellMapping& m, const GridShape& grid) {
    for (int i = 0; i < 3; ++i) {
      for (int k = 0; k < 3; ++k) r[i][k] = m.R(i, k);
      t[i] = m.t(i);
    }
    lo = m.lo;
    n[0] = m.nx;
    n[1] = m.ny;
    n[2] = m.nz;
    nx = grid.nx;
    nxy = grid.nx * grid.ny;
  }
};

// Eight points per step: three loads of 24 packed floats, split into x, y and z lanes, mapped and
// tested in one go; only steps with a point inside touch the counts. "avx2" only, never "fma":
// a fused multiply-add rounds once instead of twice and would move points on cell faces.
// Returns the number of points of the first (n / 8) * 8 that were counted. kGrown as in count_scalar.
// Where the eight points of a step come from, fastest first: packed floats (three loads and
// blends); 16-byte points x y z w, as pcl::PointXYZ and a ROS depth driver's XYZ PointCloud2 (four
// loads of two points, transposed within lanes); x, y, z as three floats followed by at least four
// more bytes in the point, as PCL's other point types and XYZRGB PointCloud2 (one 16-byte load a
// point, then a transpose); any other layout (three gathers at the point step).
struct PointSource {
  enum class Load { packed, xyzw, xyz_quads, gather };
  const std::byte* first;
  std::size_t step;  // bytes between points
  int x, y, z;       // byte offsets in a point
  Load load;
};

template <bool kGrown>
__attribute__((target("avx2"))) std::size_t count_avx2(const PointSource& src, std::size_t n, const RowMapping& m,
                                                       std::uint32_t* counts) {
  // After the blends, lane k of x holds the x of point (0,3,6,1,4,7,2,5)[k]; y and z hold the
  // same points rotated by one and two lanes, which the permutes undo. The order of points among
  // lanes does not matter for counting.
  const __m256i rotate_y = _mm256_setr_epi32(1, 2, 3, 4, 5, 6, 7, 0);
  const __m256i rotate_z = _mm256_setr_epi32(2, 3, 4, 5, 6, 7, 0, 1);
  __m256 r[3][3];
  __m256 t[3];
  __m256 lim[3];
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) r[i][k] = _mm256_set1_ps(m.r[i][k]);
    t[i] = _mm256_set1_ps(m.t[i]);
    lim[i] = _mm256_set1_ps(m.n[i]);
  }
  const __m256 lo = _mm256_set1_ps(m.lo);
  const __m256i nx = _mm256_set1_epi32(m.nx);
  const __m256i nxy = _mm256_set1_epi32(m.nxy);
  alignas(32) std::int32_t cell[8];
  std::size_t in = 0;
  const std::size_t steps = n / 8;
  // Gathers read lane k at k point steps past the step's first point.
  const __m256i lanes = _mm256_mullo_epi32(_mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7),
                                           _mm256_set1_epi32(static_cast<int>(src.step)));
  const std::byte* at = src.first;
  for (std::size_t s = 0; s < steps; ++s, at += 8 * src.step) {
    __m256 x, y, z;
    if (src.load == PointSource::Load::xyzw) {
      // Rows [p0 | p1], [p2 | p3], [p4 | p5], [p6 | p7] transposed lane by lane: x holds
      // x0 x2 x4 x6 | x1 x3 x5 x7, and y and z the same points.
      const auto* f = reinterpret_cast<const float*>(at);
      const __m256 r0 = _mm256_loadu_ps(f), r1 = _mm256_loadu_ps(f + 8);
      const __m256 r2 = _mm256_loadu_ps(f + 16), r3 = _mm256_loadu_ps(f + 24);
      const __m256 t0 = _mm256_unpacklo_ps(r0, r1);  // x0 x2 y0 y2 | x1 x3 y1 y3
      const __m256 t1 = _mm256_unpacklo_ps(r2, r3);  // x4 x6 y4 y6 | x5 x7 y5 y7
      const __m256 t2 = _mm256_unpackhi_ps(r0, r1);  // z0 z2 w0 w2 | z1 z3 w1 w3
      const __m256 t3 = _mm256_unpackhi_ps(r2, r3);
      x = _mm256_shuffle_ps(t0, t1, _MM_SHUFFLE(1, 0, 1, 0));
      y = _mm256_shuffle_ps(t0, t1, _MM_SHUFFLE(3, 2, 3, 2));
      z = _mm256_shuffle_ps(t2, t3, _MM_SHUFFLE(1, 0, 1, 0));
    } else if (src.load == PointSource::Load::xyz_quads) {
      // Points 0-3 and 4-7 as rows of x y z w, transposed into lanes.
      __m128 q[8];
      for (int k = 0; k < 8; ++k) q[k] = _mm_loadu_ps(reinterpret_cast<const float*>(at + k * src.step + src.x));
      _MM_TRANSPOSE4_PS(q[0], q[1], q[2], q[3]);
      _MM_TRANSPOSE4_PS(q[4], q[5], q[6], q[7]);
      x = _mm256_set_m128(q[4], q[0]);
      y = _mm256_set_m128(q[5], q[1]);
      z = _mm256_set_m128(q[6], q[2]);
    } else if (src.load == PointSource::Load::packed) {
      const auto* xyz = reinterpret_cast<const float*>(at);
      const __m256 a = _mm256_loadu_ps(xyz);
      const __m256 b = _mm256_loadu_ps(xyz + 8);
      const __m256 c = _mm256_loadu_ps(xyz + 16);
      x = _mm256_blend_ps(_mm256_blend_ps(a, b, 0x92), c, 0x24);
      y = _mm256_permutevar8x32_ps(_mm256_blend_ps(_mm256_blend_ps(a, b, 0x24), c, 0x49), rotate_y);
      z = _mm256_permutevar8x32_ps(_mm256_blend_ps(_mm256_blend_ps(a, b, 0x49), c, 0x92), rotate_z);
    } else {
      x = _mm256_i32gather_ps(reinterpret_cast<const float*>(at + src.x), lanes, 1);
      y = _mm256_i32gather_ps(reinterpret_cast<const float*>(at + src.y), lanes, 1);
      z = _mm256_i32gather_ps(reinterpret_cast<const float*>(at + src.z), lanes, 1);
    }
    __m256 u[3];
    __m256 keep = _mm256_castsi256_ps(_mm256_set1_epi32(-1));
    for (int i = 0; i < 3; ++i) {
      const __m256 yz = _mm256_add_ps(_mm256_mul_ps(r[i][1], y), _mm256_mul_ps(r[i][2], z));
      u[i] = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(r[i][0], x), yz), t[i]);
      // Ordered comparisons: NaN is never inside, as in the scalar loop.
      keep = _mm256_and_ps(keep, _mm256_and_ps(_mm256_cmp_ps(u[i], lo, _CMP_GE_OQ), _mm256_cmp_ps(u[i], lim[i], _CMP_LT_OQ)));
    }
    auto mask = static_cast<unsigned>(_mm256_movemask_ps(keep));
    if (mask == 0) continue;
    // Truncation, as static_cast<std::size_t> on the non-negative values that are kept; on the
    // grown grid floor first (u may be in [-1, 0)), then the integer offset of one cell.
    if constexpr (kGrown) {
      const __m256 one = _mm256_set1_ps(1.0F);
      for (auto& v : u) v = _mm256_add_ps(_mm256_floor_ps(v), one);
    }
    const __m256i ix = _mm256_cvttps_epi32(u[0]);
    const __m256i iy = _mm256_cvttps_epi32(u[1]);
    const __m256i iz = _mm256_cvttps_epi32(u[2]);
    const __m256i idx = _mm256_add_epi32(ix, _mm256_add_epi32(_mm256_mullo_epi32(nx, iy), _mm256_mullo_epi32(nxy, iz)));
    // Neighbouring pixels mostly land in one cell (a 19 cm cell is some 35 px wide at 3 m): one add
    // per distinct cell of the step, instead of one increment per point, each waiting on the last
    // when they hit the same counter. Lanes outside the area (garbage cells) are masked off.
    _mm256_store_si256(reinterpret_cast<__m256i*>(cell), idx);
    in += static_cast<std::size_t>(__builtin_popcount(mask));
    while (mask != 0) {
      const std::int32_t c = cell[__builtin_ctz(mask)];
      const auto same =
          static_cast<unsigned>(_mm256_movemask_ps(_mm256_castsi256_ps(_mm256_cmpeq_epi32(idx, _mm256_set1_epi32(c))))) &
          mask;
      counts[c] += static_cast<std::uint32_t>(__builtin_popcount(same));
      mask &= ~same;
    }
  }
  return in;
}

bool cpu_has_avx2() {
  __builtin_cpu_init();  // safe to call again; needed if we run before libgcc's constructor
  return __builtin_cpu_supports("avx2") != 0;
}

#endif

bool use_avx2() {
#ifdef CBOSTM_OCCUPANCY_AVX2
  static const bool yes = cpu_has_avx2();
  return yes;
#else
  return false;
#endif
}

// The gathers index lanes in int32: a point step past this takes the reference loop.
constexpr std::size_t kMaxGatherStep = static_cast<std::size_t>(INT_MAX) / 8;

// One run of `n` points from `first` with `map` into `out`, by the AVX2 loop where it runs.
template <bool kGrown>
void count_run(const FrameView& view, const std::byte* first, std::size_t n, const CellMapping& map,
               const GridShape& grid, bool scalar_only, AreaOccupancy& out) {
  std::size_t head = 0;
#ifdef CBOSTM_OCCUPANCY_AVX2
  // The AVX2 loop indexes cells in int32; odd grids take the reference loop.
  const bool grid_fits = grid.nx > 0 && grid.ny > 0 && grid.nz > 0 && grid.cells() <= static_cast<std::size_t>(INT_MAX);
  const PointLayout& l = view.layout();
  if (!scalar_only && use_avx2() && grid_fits && l.point_step <= kMaxGatherStep) {
    head = n / 8 * 8;
    if (head > 0) {
      const bool xyz_quads = l.y_offset == l.x_offset + 4 && l.z_offset == l.x_offset + 8 &&
                             l.x_offset + 16 <= l.point_step;
      const auto load = view.packed()                           ? PointSource::Load::packed
                        : xyz_quads && l.point_step == 16 && l.x_offset == 0 ? PointSource::Load::xyzw
                        : xyz_quads                                 ? PointSource::Load::xyz_quads
                                                                    : PointSource::Load::gather;
      const PointSource src{first, l.point_step, static_cast<int>(l.x_offset), static_cast<int>(l.y_offset),
                            static_cast<int>(l.z_offset), load};
      out.points_in_area += count_avx2<kGrown>(src, n, RowMapping(map, grid), out.counts.data());
    }
  }
#else
  (void)scalar_only;
#endif
  count_scalar<kGrown>(view, first + head * view.layout().point_step, n - head, map, grid, out);
}

PixelWindow whole(const FrameView& view) { return PixelWindow::whole(view.width(), view.height()); }

// The part of `window` inside the view's image; an unorganised view has no image to window, so
// all of it.
PixelWindow visited(const FrameView& view, const PixelWindow& window) {
  if (!view.organised()) return whole(view);
  return {window.u0, window.v0, std::min(window.u1, view.width()), std::min(window.v1, view.height())};
}

// One pass over the window's points of `view` with `map` into the cells of `grid`: one run when
// the window spans whole rows that follow one another, else one run per row.
template <bool kGrown>
AreaOccupancy count_cells(const FrameView& view, const CellMapping& map, const GridShape& grid, bool scalar_only,
                          const PixelWindow& window) {
  AreaOccupancy out;
  out.counts.assign(grid.cells(), 0);
  PixelWindow w = visited(view, window);
  if (view.empty() || w.empty()) return out;
  // Reading more pixels never changes the counts (the full pass reads them too): rows a multiple of
  // eight long, where the image allows, stay in the eight-point loop without a one-point tail.
  const std::uint32_t columns = std::min(view.width(), (w.u1 - w.u0 + 7) / 8 * 8);
  w.u1 = std::min(view.width(), w.u0 + columns);
  w.u0 = w.u1 - columns;
  if (w.u0 == 0 && w.u1 == view.width() && view.contiguous()) {
    count_run<kGrown>(view, view.row(w.v0), w.pixels(), map, grid, scalar_only, out);
  } else {
    const std::size_t first = w.u0 * view.layout().point_step;
    for (std::uint32_t r = w.v0; r < w.v1; ++r)
      count_run<kGrown>(view, view.row(r) + first, w.u1 - w.u0, map, grid, scalar_only, out);
  }
  return out;
}

AreaOccupancy count_area(const FrameView& points, const Eigen::Isometry3d& W_T_S, const AreaBox& area,
                         const GridShape& grid, const PixelWindow& window, bool scalar_only) {
  return count_cells<false>(points, CellMapping(W_T_S, area, grid), grid, scalar_only, window);
}

HalfCellOccupancy count_half_cells(const FrameView& points, const Eigen::Isometry3d& W_T_S, const AreaBox& area,
                                   const GridShape& grid, const PixelWindow& window, bool scalar_only) {
  HalfCellOccupancy out{grid, half_cell_grid(grid), {}};
  out.counts = count_cells<true>(points, doubled(CellMapping(W_T_S, area, grid)), out.fine, scalar_only, window).counts;
  return out;
}

}  // namespace

AreaOccupancy count_area_occupancy(const FrameView& points, const Eigen::Isometry3d& W_T_S,
                                   const AreaBox& area, const GridShape& grid) {
  return count_area(points, W_T_S, area, grid, whole(points), false);
}

AreaOccupancy count_area_occupancy(const FrameView& points, const Eigen::Isometry3d& W_T_S, const AreaBox& area,
                                   const GridShape& grid, const PixelWindow& window) {
  return count_area(points, W_T_S, area, grid, window, false);
}

AreaOccupancy count_area_occupancy_scalar(const FrameView& points, const Eigen::Isometry3d& W_T_S,
                                          const AreaBox& area, const GridShape& grid) {
  return count_area(points, W_T_S, area, grid, whole(points), true);
}

AreaOccupancy count_area_occupancy_scalar(const FrameView& points, const Eigen::Isometry3d& W_T_S,
                                          const AreaBox& area, const GridShape& grid, const PixelWindow& window) {
  return count_area(points, W_T_S, area, grid, window, true);
}

HalfCellOccupancy count_half_cell_occupancy(const FrameView& points, const Eigen::Isometry3d& W_T_S,
                                            const AreaBox& area, const GridShape& grid) {
  return count_half_cells(points, W_T_S, area, grid, whole(points), false);
}

HalfCellOccupancy count_half_cell_occupancy(const FrameView& points, const Eigen::Isometry3d& W_T_S,
                                            const AreaBox& area, const GridShape& grid, const PixelWindow& window) {
  return count_half_cells(points, W_T_S, area, grid, window, false);
}

HalfCellOccupancy count_half_cell_occupancy_scalar(const FrameView& points,
                                                   const Eigen::Isometry3d& W_T_S, const AreaBox& area,
                                                   const GridShape& grid) {
  return count_half_cells(points, W_T_S, area, grid, whole(points), true);
}

HalfCellOccupancy count_half_cell_occupancy_scalar(const FrameView& points, const Eigen::Isometry3d& W_T_S,
                                                   const AreaBox& area, const GridShape& grid,
                                                   const PixelWindow& window) {
  return count_half_cells(points, W_T_S, area, grid, window, true);
}

AreaOccupancy shifted_occupancy(const HalfCellOccupancy& half, const Eigen::Vector3i& shift) {
  if ((shift.array().abs() > 1).any())
    throw Error(fmt::format("shifted_occupancy: shift ({}, {}, {}) half cells: each must be -1, 0 or 1", shift.x(),
                            shift.y(), shift.z()));
  const GridShape& g = half.grid;
  const GridShape& f = half.fine;
  AreaOccupancy out;
  out.counts.assign(g.cells(), 0);
  if (half.counts.size() != f.cells()) return out;
  // Coarse cell c at shift s gathers half cells 2c + s + 1 and 2c + s + 2 along each axis.
  const Eigen::Vector3i first = shift + Eigen::Vector3i::Ones();
  for (int z = 0; z < g.nz; ++z)
    for (int y = 0; y < g.ny; ++y)
      for (int x = 0; x < g.nx; ++x) {
        const int fx = 2 * x + first.x(), fy = 2 * y + first.y(), fz = 2 * z + first.z();
        std::uint32_t n = 0;
        for (int dz = 0; dz < 2; ++dz)
          for (int dy = 0; dy < 2; ++dy)
            n += half.counts[f.index(fx, fy + dy, fz + dz)] + half.counts[f.index(fx + 1, fy + dy, fz + dz)];
        out.counts[g.index(x, y, z)] = n;
        out.points_in_area += n;
      }
  return out;
}

const char* occupancy_kernel() { return use_avx2() ? "avx2" : "scalar"; }

Signature signature_from_counts(const std::vector<std::uint32_t>& counts, std::uint32_t min_points) {
  Signature s(counts.size());
  for (std::size_t i = 0; i < counts.size(); ++i)
    if (counts[i] >= min_points) s.set(i);
  return s;
}

std::vector<Eigen::Vector3f> crop_to_area(const FrameView& points, const Eigen::Isometry3d& W_T_S,
                                          const AreaBox& area) {
  const GridShape unit{1, 1, 1};
  const CellMapping map(W_T_S, area, unit);
  const Eigen::Matrix3f W_R_S = W_T_S.linear().cast<float>();
  const Eigen::Vector3f W_t_S = W_T_S.translation().cast<float>();
  std::vector<Eigen::Vector3f> out;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3f p = points.point(i);
    if (map.inside(map.R * p + map.t)) out.emplace_back(W_R_S * p + W_t_S);
  }
  return out;
}

const std::vector<Eigen::Vector3i>& search_shifts() {
  static const std::vector<Eigen::Vector3i> shifts = [] {
    std::vector<Eigen::Vector3i> v{Eigen::Vector3i::Zero()};
    for (int y = -1; y <= 1; ++y)
      for (int x = -1; x <= 1; ++x)
        if (x != 0 || y != 0) v.emplace_back(x, y, 0);
    return v;
  }();
  return shifts;
}

std::vector<ShiftedSignature> shifted_signatures(const HalfCellOccupancy& half, std::uint32_t min_points) {
  std::vector<ShiftedSignature> out;
  for (const Eigen::Vector3i& s : search_shifts())
    out.push_back({s, signature_from_counts(shifted_occupancy(half, s).counts, min_points), {}});
  return out;
}

}  // namespace cbostm
