#include "fingering/dem/neighbor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "fingering/core/error.hpp"

namespace fingering::dem {
namespace {

int clamp_cell(double v, double lo, double cell, int n) {
  const double q = std::floor((v - lo) / cell);
  if (!(q >= 0.0)) return 0;  // also NaN
  if (q >= static_cast<double>(n - 1)) return n - 1;
  return static_cast<int>(q);
}

}  // namespace

std::size_t NeighborList::bytes() const {
  auto b = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  return b(pair_offset) + b(pair_j) + b(pair_shear) + b(wall_offset) + b(wall_id) + b(wall_shear) +
         b(ref_x) + b(ref_y) + b(ref_z) + b(cell_start_) + b(cell_items_) + b(cell_of_) +
         b(pair_count_) + b(wall_count_) + b(old_pair_offset_) + b(old_wall_offset_) +
         b(old_pair_j_) + b(old_wall_id_) + b(old_pair_shear_) + b(old_wall_shear_) + b(moved_from);
}

void NeighborList::bin(const ParticleState& s, const Container& c, double cell) {
  const std::size_t n = s.size();
  const ContainerGeometry& g = c.geometry();
  double lo[3] = {std::numeric_limits<double>::max(),
                  std::numeric_limits<double>::max(),
                  std::numeric_limits<double>::max()};
  double hi[3] = {-lo[0], -lo[1], -lo[2]};
  for (std::size_t i = 0; i < n; ++i) {
    lo[0] = std::min(lo[0], s.x[i]);
    hi[0] = std::max(hi[0], s.x[i]);
    lo[1] = std::min(lo[1], s.y[i]);
    hi[1] = std::max(hi[1], s.y[i]);
    lo[2] = std::min(lo[2], s.z[i]);
    hi[2] = std::max(hi[2], s.z[i]);
  }
  // The grid covers the particles, but never much more than the container (a particle far
  // outside is clamped into the edge cells, which keeps every pair within a cut-off in
  // neighbouring cells).
  const double margin = 2.0 * cell;
  const double clo[3] = {g.x0 - margin, g.y0 - margin, g.z0 - std::fabs(g.amplitude) - margin};
  const double chi[3] = {g.x0 + g.width + margin,
                         g.y0 + g.depth + margin,
                         g.z0 + 4.0 * g.height + std::fabs(g.amplitude) + margin};
  cell_ = cell;
  for (int a = 0; a < 3; ++a) {
    const double l = std::max(lo[a], clo[a]);
    const double h = std::max(std::min(hi[a], chi[a]), l);
    lo_[a] = l;
    n_[a] = std::max(1, static_cast<int>(std::floor((h - l) / cell)) + 1);
  }
  if (g.periodic_x) {
    lo_[0] = g.x0;
    n_[0] = static_cast<int>(std::floor(g.width / cell));
    if (n_[0] < 3) {
      throw InputError(
          "container.width_m: a periodic container must be at least 3 cut-offs wide (" +
          std::to_string(3.0 * cell) + " m)");
    }
    cell_ = cell;  // x cells are width / n_[0] >= cell wide
  }
  const std::size_t ncell = static_cast<std::size_t>(n_[0]) * static_cast<std::size_t>(n_[1]) *
                            static_cast<std::size_t>(n_[2]);
  cell_start_.assign(ncell + 1, 0);
  cell_of_.resize(n);
  cell_items_.resize(n);
  const double cx = g.periodic_x ? g.width / n_[0] : cell;
  for (std::size_t i = 0; i < n; ++i) {
    const int ix = clamp_cell(s.x[i], lo_[0], cx, n_[0]);
    const int iy = clamp_cell(s.y[i], lo_[1], cell, n_[1]);
    const int iz = clamp_cell(s.z[i], lo_[2], cell, n_[2]);
    const auto k = static_cast<std::uint32_t>((iz * n_[1] + iy) * n_[0] + ix);
    cell_of_[i] = k;
    ++cell_start_[k + 1];
  }
  for (std::size_t k = 0; k < ncell; ++k) cell_start_[k + 1] += cell_start_[k];
  // Counting sort; particles in a cell stay in index order (deterministic).
  std::vector<std::uint32_t>& fill = pair_count_;  // reused as a cursor
  fill.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i)
    cell_items_[fill[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
}

void NeighborList::sort_by_cell(ParticleState& s, bool have_old) {
  const std::size_t n = s.size();
  // cell_items_ lists the particles cell by cell, each cell in index order: the new order.
  moved_from.assign(cell_items_.begin(), cell_items_.end());
  s.permute(moved_from);
  std::vector<std::uint32_t> to(n);  // old index -> new index
  for (std::size_t a = 0; a < n; ++a) to[moved_from[a]] = static_cast<std::uint32_t>(a);
  std::vector<std::uint32_t> cell(n);
  for (std::size_t a = 0; a < n; ++a) {
    cell[a] = cell_of_[moved_from[a]];
    cell_items_[a] = static_cast<std::uint32_t>(a);
  }
  cell_of_.swap(cell);  // cell_start_ is unchanged: the same particles per cell
  if (!have_old) return;
  // The previous pair list renumbered: pair (i, j), i < j, becomes (to[i], to[j]), kept under
  // the smaller new index. Counted per new row, then each row sorted by partner (a row is a
  // few entries), so the rows are as build() makes them and the carry-over merge applies. The
  // renumbered lists are written into the current lists' storage (the lists of two builds ago,
  // which this build overwrites anyway), so a sort needs no second copy of the lists.
  std::vector<std::size_t>& off = pair_offset;
  off.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = old_pair_offset_[i]; k < old_pair_offset_[i + 1]; ++k)
      ++off[std::min(to[i], to[old_pair_j_[k]]) + 1];
  for (std::size_t a = 0; a < n; ++a) off[a + 1] += off[a];
  std::vector<std::size_t> fill(off.begin(), off.end() - 1);
  std::vector<std::uint32_t>& pj = pair_j;
  std::vector<double>& sh = pair_shear;
  pj.resize(old_pair_j_.size());
  sh.resize(old_pair_shear_.size());
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t k = old_pair_offset_[i]; k < old_pair_offset_[i + 1]; ++k) {
      const std::uint32_t a = to[i], b = to[old_pair_j_[k]];
      const bool swapped = b < a;
      const std::size_t q = fill[swapped ? b : a]++;
      pj[q] = swapped ? a : b;
      for (int c = 0; c < 3; ++c) {
        const double v = old_pair_shear_[3 * k + c];
        sh[3 * q + c] = swapped ? -v : v;
      }
    }
  }
  for (std::size_t a = 0; a < n; ++a) {  // insertion sort of row a by partner, springs along
    for (std::size_t q = off[a] + 1; q < off[a + 1]; ++q) {
      for (std::size_t p = q; p > off[a] && pj[p - 1] > pj[p]; --p) {
        std::swap(pj[p - 1], pj[p]);
        for (int c = 0; c < 3; ++c) std::swap(sh[3 * (p - 1) + c], sh[3 * p + c]);
      }
    }
  }
  old_pair_offset_.swap(off);
  old_pair_j_.swap(pj);
  old_pair_shear_.swap(sh);
  // Wall rows move with their particle unchanged.
  std::vector<std::size_t>& woff = wall_offset;
  woff.assign(n + 1, 0);
  for (std::size_t a = 0; a < n; ++a)
    woff[a + 1] = woff[a] + old_wall_offset_[moved_from[a] + 1] - old_wall_offset_[moved_from[a]];
  std::vector<std::uint8_t>& wid = wall_id;
  std::vector<double>& wsh = wall_shear;
  wid.resize(old_wall_id_.size());
  wsh.resize(old_wall_shear_.size());
  for (std::size_t a = 0; a < n; ++a) {
    const std::size_t src = old_wall_offset_[moved_from[a]];
    for (std::size_t e = 0; e < woff[a + 1] - woff[a]; ++e) {
      wid[woff[a] + e] = old_wall_id_[src + e];
      for (int c = 0; c < 3; ++c) wsh[3 * (woff[a] + e) + c] = old_wall_shear_[3 * (src + e) + c];
    }
  }
  old_wall_offset_.swap(woff);
  old_wall_id_.swap(wid);
  old_wall_shear_.swap(wsh);
}

template <bool Fill>
void NeighborList::scan(
    const ParticleState& s, const Container& c, double t, double skin, int threads) {
  const std::size_t n = s.size();
  const ContainerGeometry& g = c.geometry();
  const bool px = g.periodic_x;
  const double width = g.width, half = 0.5 * g.width;
  const std::vector<int>& walls = c.walls();
  double wall_pos[kWallCount];
  for (int w : walls) wall_pos[w] = c.position(w, t);
  const int nx = n_[0], ny = n_[1], nz = n_[2];
#pragma omp parallel for num_threads(threads) if (threads > 1) schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t k = cell_of_[i];
    const int ix = static_cast<int>(k % static_cast<std::uint32_t>(nx));
    const int iy =
        static_cast<int>((k / static_cast<std::uint32_t>(nx)) % static_cast<std::uint32_t>(ny));
    const int iz = static_cast<int>(k / static_cast<std::uint32_t>(nx * ny));
    const double xi = s.x[i], yi = s.y[i], zi = s.z[i], ri = s.radius[i];
    std::uint32_t count = 0;
    std::uint32_t* out = Fill ? pair_j.data() + pair_offset[i] : nullptr;
    for (int dz = -1; dz <= 1; ++dz) {
      const int cz = iz + dz;
      if (cz < 0 || cz >= nz) continue;
      for (int dy = -1; dy <= 1; ++dy) {
        const int cy = iy + dy;
        if (cy < 0 || cy >= ny) continue;
        for (int dxc = -1; dxc <= 1; ++dxc) {
          int cxx = ix + dxc;
          if (px) {
            cxx = (cxx + nx) % nx;
          } else if (cxx < 0 || cxx >= nx) {
            continue;
          }
          const std::size_t cell = static_cast<std::size_t>((cz * ny + cy) * nx + cxx);
          for (std::uint32_t q = cell_start_[cell]; q < cell_start_[cell + 1]; ++q) {
            const std::uint32_t j = cell_items_[q];
            if (j <= i) continue;
            double dx = xi - s.x[j];
            if (px) {
              if (dx > half)
                dx -= width;
              else if (dx < -half)
                dx += width;
            }
            const double dy2 = yi - s.y[j], dz2 = zi - s.z[j];
            const double cut = ri + s.radius[j] + skin;
            if (dx * dx + dy2 * dy2 + dz2 * dz2 < cut * cut) {
              if constexpr (Fill) out[count] = j;
              ++count;
            }
          }
        }
      }
    }
    if constexpr (Fill) {
      std::sort(out, out + count);
    } else {
      pair_count_[i] = count;
    }
    std::uint32_t wc = 0;
    for (int w : walls) {
      const Plane& p = c.plane(w);
      const double pos = p.axis == 0 ? xi : (p.axis == 1 ? yi : zi);
      const double dist = p.sign * (pos - wall_pos[w]);
      if (dist < ri + skin) {
        if constexpr (Fill) wall_id[wall_offset[i] + wc] = static_cast<std::uint8_t>(w);
        ++wc;
      }
    }
    if constexpr (!Fill) wall_count_[i] = wc;
  }
}

void NeighborList::build(
    ParticleState& s, const Container& c, double t, double skin, int threads, bool sort) {
  const std::size_t n = s.size();
  const ContainerGeometry& g = c.geometry();
  if (g.periodic_x) {
    for (std::size_t i = 0; i < n; ++i) {
      double rel = s.x[i] - g.x0;
      rel -= g.width * std::floor(rel / g.width);
      if (rel >= g.width) rel = 0.0;
      s.x[i] = g.x0 + rel;
    }
  }
  double rmax = 0.0;
  for (std::size_t i = 0; i < n; ++i) rmax = std::max(rmax, s.radius[i]);
  std::swap(old_pair_offset_, pair_offset);
  std::swap(old_pair_j_, pair_j);
  std::swap(old_pair_shear_, pair_shear);
  std::swap(old_wall_offset_, wall_offset);
  std::swap(old_wall_id_, wall_id);
  std::swap(old_wall_shear_, wall_shear);
  const bool have_old = old_pair_offset_.size() == n + 1;

  bin(s, c, 2.0 * rmax + skin);
  if (sort) {
    sort_by_cell(s, have_old);
  } else {
    moved_from.clear();
  }
  pair_count_.resize(n);
  wall_count_.resize(n);
  scan<false>(s, c, t, skin, threads);
  pair_offset.resize(n + 1);
  wall_offset.resize(n + 1);
  pair_offset[0] = 0;
  wall_offset[0] = 0;
  for (std::size_t i = 0; i < n; ++i) {
    pair_offset[i + 1] = pair_offset[i] + pair_count_[i];
    wall_offset[i + 1] = wall_offset[i] + wall_count_[i];
  }
  pair_j.resize(pair_offset[n]);
  wall_id.resize(wall_offset[n]);
  scan<true>(s, c, t, skin, threads);
  pair_shear.assign(3 * pair_j.size(), 0.0);
  wall_shear.assign(3 * wall_id.size(), 0.0);
  if (have_old) {
    // Carry the springs over: both lists of i are sorted, so one merge per particle.
#pragma omp parallel for num_threads(threads) if (threads > 1) schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      std::size_t a = old_pair_offset_[i];
      const std::size_t ae = old_pair_offset_[i + 1];
      for (std::size_t b = pair_offset[i]; b < pair_offset[i + 1] && a < ae; ++b) {
        while (a < ae && old_pair_j_[a] < pair_j[b]) ++a;
        if (a < ae && old_pair_j_[a] == pair_j[b]) {
          for (int k = 0; k < 3; ++k) pair_shear[3 * b + k] = old_pair_shear_[3 * a + k];
        }
      }
      std::size_t wa = old_wall_offset_[i];
      const std::size_t wae = old_wall_offset_[i + 1];
      for (std::size_t b = wall_offset[i]; b < wall_offset[i + 1] && wa < wae; ++b) {
        while (wa < wae && old_wall_id_[wa] < wall_id[b]) ++wa;
        if (wa < wae && old_wall_id_[wa] == wall_id[b]) {
          for (int k = 0; k < 3; ++k) wall_shear[3 * b + k] = old_wall_shear_[3 * wa + k];
        }
      }
    }
  }
  ref_x = s.x;
  ref_y = s.y;
  ref_z = s.z;
  ref_offset = c.offset(t);
  ++builds;
}

}  // namespace fingering::dem
