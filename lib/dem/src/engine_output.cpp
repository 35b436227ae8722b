// What the engine reports of its state (engine.hpp): energies, diagnostics of the last record
// step, the snapshot and the contacts.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "fingering/core/error.hpp"
#include "fingering/dem/engine.hpp"

namespace fingering::dem {

double Engine::kinetic_energy() const {
  double ke = 0.0;
  for (std::size_t i = 0; i < s_.size(); ++i) {
    const double v2 = s_.vx[i] * s_.vx[i] + s_.vy[i] * s_.vy[i] + s_.vz[i] * s_.vz[i];
    const double w2 = s_.wx[i] * s_.wx[i] + s_.wy[i] * s_.wy[i] + s_.wz[i] * s_.wz[i];
    ke += 0.5 * s_.mass[i] * v2 + 0.5 * w2 / s_.inv_inertia[i];
  }
  return ke;
}

Diagnostics Engine::diagnostics() const {
  Diagnostics d = diag_;
  d.kinetic_energy = kinetic_energy();
  return d;
}

double Engine::potential_energy() const {
  // U = (8/15) E* sqrt(R*) delta^(5/2) per contact (integral of k_n delta), plus m g z.
  const ContainerGeometry& g = box_.geometry();
  const std::size_t ns = params_.species.size();
  const double t = time();
  double u = 0.0;
  for (std::size_t i = 0; i < s_.size(); ++i) {
    u += s_.mass[i] * params_.gravity * s_.z[i];
    for (std::size_t k = lists_.pair_offset[i]; k < lists_.pair_offset[i + 1]; ++k) {
      const std::uint32_t j = lists_.pair_j[k];
      double dx = s_.x[i] - s_.x[j];
      if (g.periodic_x) dx -= g.width * std::round(dx / g.width);
      const double dy = s_.y[i] - s_.y[j], dz = s_.z[i] - s_.z[j];
      const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
      const double delta = s_.radius[i] + s_.radius[j] - r;
      if (delta <= 0.0) continue;
      const double reff = s_.radius[i] * s_.radius[j] / (s_.radius[i] + s_.radius[j]);
      const double es = pair_table_[s_.species[i] * ns + s_.species[j]].e_star;
      u += 8.0 / 15.0 * es * std::sqrt(reff) * std::pow(delta, 2.5);
    }
    for (std::size_t k = lists_.wall_offset[i]; k < lists_.wall_offset[i + 1]; ++k) {
      const int w = lists_.wall_id[k];
      const Plane& p = box_.plane(w);
      const double pos = p.axis == 0 ? s_.x[i] : (p.axis == 1 ? s_.y[i] : s_.z[i]);
      const double delta = s_.radius[i] - p.sign * (pos - box_.position(w, t));
      if (delta <= 0.0) continue;
      u += 8.0 / 15.0 * wall_table_[s_.species[i]].e_star * std::sqrt(s_.radius[i]) *
           std::pow(delta, 2.5);
    }
  }
  return u;
}

particles::Snapshot Engine::snapshot() const {
  particles::Snapshot out;
  const std::size_t n = s_.size();
  const ContainerGeometry& g = box_.geometry();
  const double off = box_.offset(time());
  out.step = step_;
  out.time_s = time();
  out.time_known = true;
  out.box.lo = Eigen::Vector3d(g.x0, g.y0, g.z0 + off);
  out.box.hi = Eigen::Vector3d(g.x0 + g.width, g.y0 + g.depth, g.z0 + g.height + off);
  out.box.periodic = {g.periodic_x, false, false};
  out.source = "fingering simulate, step " + std::to_string(step_);
  // Output place o holds the particle given o-th (input order), whatever the sorting.
  std::vector<std::uint32_t> at(n);
  for (std::size_t i = 0; i < n; ++i) at[input_index_[i]] = static_cast<std::uint32_t>(i);
  out.id.resize(n);
  out.type.resize(n);
  out.position_m.resize(n);
  out.velocity_m_per_s.resize(n);
  out.omega_rad_per_s.resize(n);
  out.force_n.resize(n);
  out.radius_m.resize(n);
  out.mass_kg.resize(n);
  out.density_kg_per_m3.resize(n);
  for (std::size_t o = 0; o < n; ++o) {
    const std::size_t i = at[o];
    out.id[o] = s_.id[i];
    out.type[o] = params_.species[s_.species[i]].type;
    out.position_m[o] = Eigen::Vector3d(s_.x[i], s_.y[i], s_.z[i]);
    out.velocity_m_per_s[o] = Eigen::Vector3d(s_.vx[i], s_.vy[i], s_.vz[i]);
    out.omega_rad_per_s[o] = Eigen::Vector3d(s_.wx[i], s_.wy[i], s_.wz[i]);
    out.force_n[o] = Eigen::Vector3d(s_.fx[i], s_.fy[i], s_.fz[i]);
    out.radius_m[o] = s_.radius[i];
    out.mass_kg[o] = s_.mass[i];
    out.density_kg_per_m3[o] =
        s_.mass[i] / (4.0 / 3.0 * std::numbers::pi * s_.radius[i] * s_.radius[i] * s_.radius[i]);
  }
  out.columns = {"id",
                 "type",
                 "x",
                 "y",
                 "z",
                 "vx",
                 "vy",
                 "vz",
                 "fx",
                 "fy",
                 "fz",
                 "radius",
                 "mass",
                 "density",
                 "omegax",
                 "omegay",
                 "omegaz"};
  return out;
}

particles::Contacts Engine::contacts() const {
  FINGERING_ASSERT(recorded_ && pair_force_.size() == 3 * lists_.pairs(),
                   "contacts() needs a record step with the current lists");
  particles::Contacts c;
  c.step = step_;
  c.source = "fingering simulate, step " + std::to_string(step_);
  const ContainerGeometry& g = box_.geometry();
  const double t = time();
  const double off = box_.offset(t);
  c.box.lo = Eigen::Vector3d(g.x0, g.y0, g.z0 + off);
  c.box.hi = Eigen::Vector3d(g.x0 + g.width, g.y0 + g.depth, g.z0 + g.height + off);
  c.box.periodic = {g.periodic_x, false, false};
  auto add = [&](std::int64_t a,
                 std::int64_t b,
                 const Eigen::Vector3d& f,
                 const Eigen::Vector3d& cp,
                 const Eigen::Vector3d& pi,
                 const Eigen::Vector3d& pjv,
                 std::uint8_t per,
                 int mesh) {
    c.id_i.push_back(a);
    c.id_j.push_back(b);
    c.force_on_i_n.push_back(f);
    c.contact_point_m.push_back(cp);
    c.position_i_m.push_back(pi);
    c.position_j_m.push_back(pjv);
    c.periodic.push_back(per);
    c.wall_mesh_id.push_back(mesh);
  };
  // Rows in input order, as an engine that never sorted writes them: by the first particle's
  // input place, its pairs (partners later in input order, ascending) before its walls. A pair
  // whose list order is the reverse of its input order is written from its other particle: the
  // force on that one is minus the stored force on the list's i.
  struct Row {
    std::uint32_t first, second;  ///< input places; second: the partner, or n + wall
    std::size_t entry;            ///< index into the pair or wall list
    bool swapped;                 ///< the list's i is the row's j
  };
  const std::size_t n = s_.size();
  std::vector<Row> rows;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t k = lists_.pair_offset[i]; k < lists_.pair_offset[i + 1]; ++k) {
      const std::uint32_t a = input_index_[i], b = input_index_[lists_.pair_j[k]];
      rows.push_back(a < b ? Row{a, b, k, false} : Row{b, a, k, true});
    }
    for (std::size_t k = lists_.wall_offset[i]; k < lists_.wall_offset[i + 1]; ++k)
      rows.push_back(
          Row{input_index_[i], static_cast<std::uint32_t>(n + lists_.wall_id[k]), k, false});
  }
  std::sort(rows.begin(), rows.end(), [](const Row& p, const Row& q) {
    return p.first != q.first ? p.first < q.first : p.second < q.second;
  });
  std::vector<std::uint32_t> at(n);
  for (std::size_t i = 0; i < n; ++i) at[input_index_[i]] = static_cast<std::uint32_t>(i);
  for (const Row& row : rows) {
    const std::size_t i = at[row.first];
    const Eigen::Vector3d xi(s_.x[i], s_.y[i], s_.z[i]);
    if (row.second < n) {
      const std::size_t k = row.entry;
      const std::size_t j = at[row.second];
      Eigen::Vector3d d = xi - Eigen::Vector3d(s_.x[j], s_.y[j], s_.z[j]);
      if (pair_periodic_[k]) d.x() -= g.width * std::round(d.x() / g.width);
      const double r = d.norm();
      const double delta = s_.radius[i] + s_.radius[j] - r;
      if (delta <= 0.0) continue;
      const Eigen::Vector3d nrm = d / r;
      const double sign = row.swapped ? -1.0 : 1.0;
      add(s_.id[i],
          s_.id[j],
          sign *
              Eigen::Vector3d(pair_force_[3 * k], pair_force_[3 * k + 1], pair_force_[3 * k + 2]),
          xi - (s_.radius[i] - 0.5 * delta) * nrm,
          xi,
          Eigen::Vector3d(s_.x[j], s_.y[j], s_.z[j]),
          pair_periodic_[k],
          -1);
    } else {
      const std::size_t k = row.entry;
      const int w = lists_.wall_id[k];
      const Plane& p = box_.plane(w);
      const double pos = p.axis == 0 ? s_.x[i] : (p.axis == 1 ? s_.y[i] : s_.z[i]);
      const double dist = p.sign * (pos - box_.position(w, t));
      if (dist >= s_.radius[i]) continue;
      Eigen::Vector3d cp = xi;
      cp[p.axis] = box_.position(w, t);
      add(s_.id[i],
          particles::Contacts::kWallId,
          Eigen::Vector3d(
              wall_force_entry_[3 * k], wall_force_entry_[3 * k + 1], wall_force_entry_[3 * k + 2]),
          cp,
          xi,
          cp,
          0,
          w);
    }
  }
  return c;
}

}  // namespace fingering::dem
