#include <string>

#include "fingering/coarsegrain/coarse_grain.hpp"
#include "fingering/core/error.hpp"

namespace fingering::coarsegrain {

void TimeAverage::add(const Fields& f) {
  if (count_ == 0) {
    sum_ = f;
    sum_.time_s = f.time_s;
    count_ = f.snapshots == 0 ? 1 : f.snapshots;
    // A Fields that is itself an average enters with its weight.
    if (count_ > 1) {
      const double w = static_cast<double>(count_);
      sum_.density_kg_per_m3 *= w;
      sum_.solid_fraction *= w;
      for (auto& [type, phi] : sum_.solid_fraction_by_type) phi *= w;
      sum_.momentum_kg_per_m2_s *= w;
      sum_.kinetic_stress_pa *= w;
      sum_.contact_stress_pa *= w;
      sum_.time_s *= w;
    }
    return;
  }
  const std::string what = f.source.empty() ? std::string("snapshot") : f.source;
  if (!(f.grid == sum_.grid))
    throw InputError(what +
                     ": its coarse-graining grid (region or cells) differs from the first "
                     "snapshot's (the box changed between dumps? set the region explicitly)");
  if (f.kernel != sum_.kernel || f.width_m != sum_.width_m)
    throw InputError(what +
                     ": coarse-grained with another kernel or width than the first snapshot");
  const double w = f.snapshots == 0 ? 1.0 : static_cast<double>(f.snapshots);
  sum_.density_kg_per_m3 += w * f.density_kg_per_m3;
  sum_.solid_fraction += w * f.solid_fraction;
  for (const auto& [type, phi] : f.solid_fraction_by_type) {
    auto it = sum_.solid_fraction_by_type.find(type);
    if (it == sum_.solid_fraction_by_type.end())
      sum_.solid_fraction_by_type.emplace(type, w * phi);
    else
      it->second += w * phi;
  }
  sum_.momentum_kg_per_m2_s += w * f.momentum_kg_per_m2_s;
  sum_.kinetic_stress_pa += w * f.kinetic_stress_pa;
  sum_.contact_stress_pa += w * f.contact_stress_pa;
  sum_.time_s += w * f.time_s;
  // A field missing from one snapshot makes the mean of that field partial: say so.
  sum_.with_velocity = sum_.with_velocity && f.with_velocity;
  sum_.with_contacts = sum_.with_contacts && f.with_contacts;
  count_ += f.snapshots == 0 ? 1 : f.snapshots;
}

Fields TimeAverage::result() const {
  if (count_ == 0) throw InputError("time average: no snapshots to average");
  Fields out = sum_;
  const double inv = 1.0 / static_cast<double>(count_);
  out.snapshots = count_;
  out.time_s = sum_.time_s * inv;
  out.density_kg_per_m3 *= inv;
  out.solid_fraction *= inv;
  for (auto& [type, phi] : out.solid_fraction_by_type) phi *= inv;
  out.momentum_kg_per_m2_s *= inv;
  out.kinetic_stress_pa *= inv;
  out.contact_stress_pa *= inv;
  out.has_mass = out.density_kg_per_m3 > 0.0;
  out.velocity_m_per_s.setZero();
  for (Eigen::Index i = 0; i < out.density_kg_per_m3.size(); ++i)
    if (out.has_mass[i])
      out.velocity_m_per_s.row(i) = out.momentum_kg_per_m2_s.row(i) / out.density_kg_per_m3[i];
  out.stress_pa = out.kinetic_stress_pa + out.contact_stress_pa;
  out.pressure_pa = (out.stress_pa.col(0) + out.stress_pa.col(4) + out.stress_pa.col(8)) / 3.0;
  return out;
}

Fields coarse_grain_average(std::span<const particles::Snapshot> snapshots,
                            std::span<const std::vector<particles::Contacts>> contacts,
                            const Options& options) {
  if (!contacts.empty() && contacts.size() != snapshots.size())
    throw InputError("time average: " + std::to_string(contacts.size()) + " contact sets for " +
                     std::to_string(snapshots.size()) +
                     " snapshots (expected one per snapshot or none)");
  TimeAverage avg;
  for (std::size_t i = 0; i < snapshots.size(); ++i)
    avg.add(contacts.empty()
                ? coarse_grain(snapshots[i], nullptr, options)
                : coarse_grain(
                      snapshots[i], std::span<const particles::Contacts>(contacts[i]), options));
  return avg.result();
}

}  // namespace fingering::coarsegrain
