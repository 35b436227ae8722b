// The fields of coarse-graining: the kernel sums scaled by the averaged extent and turned into
// velocity, kinetic and contact stress and pressure; and the public entry points, which run
// prepare -> accumulate -> finish (prepared.hpp).
#include <Eigen/Core>
#include <span>
#include <utility>

#include "fingering/coarsegrain/coarse_grain.hpp"
#include "fingering/core/error.hpp"
#include "fingering/particles/snapshot_source.hpp"
#include "prepared.hpp"

namespace fingering::coarsegrain {

namespace detail {

Fields finish(Prepared& P, Accum& acc, const Options& options) {
  Fields out = std::move(P.fields);
  const double inv_avg = P.inv_avg;
  const auto ni = static_cast<Eigen::Index>(acc.n);
  out.density_kg_per_m3 = std::move(acc.density);
  out.density_kg_per_m3 *= inv_avg;
  out.solid_fraction = std::move(acc.phi);
  out.solid_fraction *= inv_avg;
  for (std::size_t t = 0; t < P.types.size(); ++t) {
    acc.phi_type[t] *= inv_avg;
    out.solid_fraction_by_type[P.types[t]] = std::move(acc.phi_type[t]);
  }
  out.momentum_kg_per_m2_s = std::move(acc.momentum);
  out.momentum_kg_per_m2_s *= inv_avg;
  out.has_mass = out.density_kg_per_m3 > 0.0;
  out.velocity_m_per_s = VectorField::Zero(ni, 3);
  out.kinetic_stress_pa = TensorField::Zero(ni, 9);
  for (Eigen::Index a = 0; a < 3; ++a) {
    for (Eigen::Index i = 0; i < ni; ++i)
      if (out.has_mass[i])
        out.velocity_m_per_s(i, a) = out.momentum_kg_per_m2_s(i, a) / out.density_kg_per_m3[i];
  }
  if (P.with_velocity) {
    const bool field_point = options.kinetic_reference == KineticReference::kFieldPoint;
    for (std::size_t c = 0; c < 6; ++c) {
      const int a = kSym[c][0], b = kSym[c][1];
      for (Eigen::Index i = 0; i < ni; ++i) {
        double v = acc.vv(i, static_cast<Eigen::Index>(c)) * inv_avg;
        if (field_point && out.has_mass[i])
          v -= out.momentum_kg_per_m2_s(i, a) * out.momentum_kg_per_m2_s(i, b) /
               out.density_kg_per_m3[i];
        out.kinetic_stress_pa(i, component(a, b)) = v;
        out.kinetic_stress_pa(i, component(b, a)) = v;
      }
    }
  }
  acc.vv.resize(0, 6);
  out.contact_stress_pa = std::move(acc.contact);
  out.contact_stress_pa *= inv_avg;
  out.stress_pa = out.kinetic_stress_pa + out.contact_stress_pa;
  out.pressure_pa = (out.stress_pa.col(0) + out.stress_pa.col(4) + out.stress_pa.col(8)) / 3.0;
  return out;
}

}  // namespace detail

Fields coarse_grain(const particles::Frame& frame, const Options& options) {
  FINGERING_ASSERT(frame.matches.size() == frame.contacts.size(),
                   "a frame's contacts are matched by particles::check_frame");
  detail::Prepared P;
  detail::prepare(frame, options, P);
  detail::Accum acc = detail::accumulate(P, options);
  return detail::finish(P, acc, options);
}

Fields coarse_grain(const particles::Snapshot& snapshot,
                    std::span<const particles::Contacts> contacts,
                    const Options& options) {
  particles::Frame frame;
  frame.snapshot = snapshot;
  frame.contacts.assign(contacts.begin(), contacts.end());
  particles::check_frame(frame);
  return coarse_grain(frame, options);
}

}  // namespace fingering::coarsegrain
